; a derived predicate (non-recursive): a room is safe when every door of it is closed
(define (domain derived-probe)
  (:requirements :strips :typing :derived-predicates :negative-preconditions :universal-preconditions)
  (:types room door)
  (:predicates (door-of ?d - door ?r - room) (closed ?d - door) (safe ?r - room) (slept ?r - room))
  (:derived (safe ?r - room) (forall (?d - door) (or (not (door-of ?d ?r)) (closed ?d))))
  (:action close :parameters (?d - door) :precondition (not (closed ?d)) :effect (closed ?d))
  (:action sleep :parameters (?r - room) :precondition (safe ?r) :effect (slept ?r)))
