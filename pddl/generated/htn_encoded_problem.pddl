(define (problem mission1-phase5-task-htn-strips-problem)
 (:domain mission1-phase5-task-htn-strips-domain)
 (:objects
   ecomapper - auv
   left right front back - area
   warship glider coral_reef - target
   s0 s1 s2 s3 - slot
 )
 (:init
              (succ s0 s1)
              (succ s1 s2)
              (succ s2 s3)
              (task_mission warship s1)
              (top s1)
 )
 (:goal (and 
           (top s0)
        )
 )
)
