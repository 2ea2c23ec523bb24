; Mission 3, situation 1: the velocity dropped (flag 2); the state is rewritten with `replanned`
; and the mission goal gives way to the vehicle's safety.
(define (problem mission3-rescue)
  (:domain auv)
  (:objects
    ecomapper - auv
    left right front back - area
    warship glider coral_reef - target)
  (:init (replanned) (navigated ecomapper) (explored front))
  (:goal (rescued ecomapper)))
