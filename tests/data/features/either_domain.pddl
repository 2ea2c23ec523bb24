; `either` types: a parameter and a predicate argument of two types
(define (domain either-probe)
  (:requirements :strips :typing)
  (:types truck plane - vehicle place)
  (:predicates (at ?v - (either truck plane) ?p - place) (visited ?p - place))
  (:action move
    :parameters (?v - (either truck plane) ?from ?to - place)
    :precondition (at ?v ?from)
    :effect (and (not (at ?v ?from)) (at ?v ?to) (visited ?to))))
