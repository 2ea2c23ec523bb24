; a universal effect: unloading empties the truck of every package
(define (domain forall-probe)
  (:requirements :strips :typing :conditional-effects :universal-preconditions)
  (:types package)
  (:predicates (in ?p - package) (delivered ?p - package) (arrived))
  (:action arrive :parameters () :precondition (and) :effect (arrived))
  (:action unload :parameters ()
    :precondition (arrived)
    :effect (forall (?p - package) (when (in ?p) (and (not (in ?p)) (delivered ?p))))))
