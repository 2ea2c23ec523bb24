; a recursive derived predicate (reachability): no engine here takes it
(define (domain derived-recursive-probe)
  (:requirements :strips :typing :derived-predicates)
  (:types node)
  (:predicates (edge ?a ?b - node) (reach ?a ?b - node) (at ?n - node) (done))
  (:derived (reach ?a ?b - node) (edge ?a ?b))
  (:derived (reach ?a ?b - node) (exists (?c - node) (and (edge ?a ?c) (reach ?c ?b))))
  (:action finish :parameters (?n - node) :precondition (and (at ?n) (reach ?n ?n)) :effect (done)))
