; equality: a move between two different cells
(define (domain equality-probe)
  (:requirements :strips :typing :equality :negative-preconditions)
  (:types cell)
  (:predicates (token ?c - cell) (moved))
  (:action move :parameters (?a ?b - cell)
    :precondition (and (token ?a) (not (= ?a ?b)))
    :effect (and (not (token ?a)) (token ?b) (moved))))
