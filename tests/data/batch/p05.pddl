; unsolvable: no gripper is free
(define (problem gripper-stuck)
  (:domain gripper-strips)
  (:objects rooma roomb - room ball1 - ball left - gripper)
  (:init (at-robby rooma) (at ball1 rooma))
  (:goal (and (at ball1 roomb))))
