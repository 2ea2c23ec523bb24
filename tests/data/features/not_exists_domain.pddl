; a negated quantified precondition: leave only when no guest is left inside
(define (domain not-exists-probe)
  (:requirements :strips :typing :negative-preconditions :existential-preconditions)
  (:types guest)
  (:predicates (inside ?g - guest) (locked))
  (:action usher :parameters (?g - guest) :precondition (inside ?g) :effect (not (inside ?g)))
  (:action lock :parameters ()
    :precondition (not (exists (?g - guest) (inside ?g)))
    :effect (locked)))
