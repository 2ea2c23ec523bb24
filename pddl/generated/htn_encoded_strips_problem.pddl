(define (problem ncrm_mission1-phase5-task-htn-strips-problem)
 (:domain ncrm_mission1-phase5-task-htn-strips-domain)
 (:objects
   ecomapper - auv
   left right front back - area
   warship glider coral_reef - target
 )
 (:init
              (not_detected warship)
              (task_mission warship s1)
              (top s1)
              (not_explored left)
              (not_explored right)
              (not_explored front)
              (not_explored back)
              (not_env_sensed)
              (not_detected glider)
              (not_detected coral_reef)
              (not_approached warship)
              (not_approached glider)
              (not_approached coral_reef)
              (not_captured warship)
              (not_captured glider)
              (not_captured coral_reef)
              (not_reported warship)
              (not_reported glider)
              (not_reported coral_reef)
              (not_replanned)
 )
 (:goal (and 
           (top s0)
        )
 )
)
