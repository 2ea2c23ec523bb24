(define (problem mission1-phase5-task-htn-strips-problem)
 (:domain mission1-phase5-task-htn-strips-domain)
 (:objects
   ecomapper - auv
   left right front back - area
   warship glider coral_reef - target
 )
 (:init
              (task_mission warship s1)
              (top s1)
 )
 (:goal (and 
           (top s0)
        )
 )
)
