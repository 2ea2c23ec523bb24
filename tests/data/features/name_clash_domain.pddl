; a type and an object of the same name: `cart`
(define (domain name-clash-probe)
  (:requirements :strips :typing)
  (:types cart place)
  (:predicates (at ?c - cart ?p - place))
  (:action push :parameters (?c - cart ?from ?to - place)
    :precondition (at ?c ?from)
    :effect (and (not (at ?c ?from)) (at ?c ?to))))
