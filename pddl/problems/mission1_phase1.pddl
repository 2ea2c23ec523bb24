; Mission 1, phase 1: nothing in view yet; explore the front area to look for the warship.
(define (problem mission1-phase1)
  (:domain auv)
  (:objects
    ecomapper - auv
    left right front back - area
    warship glider coral_reef - target)
  (:init)
  (:goal (reported warship)))
