; a conditional effect: the light toggles
(define (domain conditional-probe)
  (:requirements :strips :typing :conditional-effects :negative-preconditions)
  (:types lamp)
  (:predicates (on ?l - lamp) (pressed ?l - lamp))
  (:action press :parameters (?l - lamp)
    :precondition (not (pressed ?l))
    :effect (and (pressed ?l) (when (on ?l) (not (on ?l))) (when (not (on ?l)) (on ?l)))))
