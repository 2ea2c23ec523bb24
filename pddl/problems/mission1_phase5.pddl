; Mission 1, phase 5 of the paper: the warship is in view.
; s_init = (not (approached warship)) (detected warship) (not (reported warship))
; s_goal = (reported warship)
(define (problem mission1-phase5)
  (:domain auv)
  (:objects
    ecomapper - auv
    left right front back - area
    warship glider coral_reef - target)
  (:init (detected warship))
  (:goal (reported warship)))
