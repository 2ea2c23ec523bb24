(define (domain mission1-phase5-task-htn-strips-domain)
 (:requirements :strips :typing :negative-preconditions)
 (:types auv area target slot)
 (:constants
   s0 s1 s2 s3 - slot
 )
 (:predicates 
             (navigated ?auv - auv)
             (explored ?area - area)
             (env_sensed)
             (detected ?t - target)
             (approached ?t - target)
             (captured ?t - target)
             (reported ?t - target)
             (replanned)
             (rescued ?auv - auv)
             (top ?s - slot)
             (task_mission ?t - target ?s - slot)
             (task_search ?t - target ?s - slot)
             (task_look ?t - target ?area - area ?s - slot)
             (task_reach ?t - target ?s - slot)
             (task_explore ?area - area ?s - slot)
             (task_survey ?t - target ?s - slot)
             (task_recover ?s - slot)
             (do_navigate ?auv - auv ?area - area ?s - slot)
             (do_sense ?auv - auv ?t - target ?s - slot)
             (do_approach ?t - target ?s - slot)
             (do_capture ?t - target ?s - slot)
             (do_report ?t - target ?s - slot)
             (do_rescue ?auv - auv ?s - slot)
 )
 (:action navigate_s1
  :parameters ( ?auv - auv ?area - area)
  :precondition (and (not (replanned)) (not (explored ?area)) (top s1) (do_navigate ?auv ?area s1))
  :effect (and (navigated ?auv) (explored ?area) (not (env_sensed)) (not (do_navigate ?auv ?area s1)) (not (top s1)) (top s0)))
 (:action navigate_s2
  :parameters ( ?auv - auv ?area - area)
  :precondition (and (not (replanned)) (not (explored ?area)) (top s2) (do_navigate ?auv ?area s2))
  :effect (and (navigated ?auv) (explored ?area) (not (env_sensed)) (not (do_navigate ?auv ?area s2)) (not (top s2)) (top s1)))
 (:action navigate_s3
  :parameters ( ?auv - auv ?area - area)
  :precondition (and (not (replanned)) (not (explored ?area)) (top s3) (do_navigate ?auv ?area s3))
  :effect (and (navigated ?auv) (explored ?area) (not (env_sensed)) (not (do_navigate ?auv ?area s3)) (not (top s3)) (top s2)))
 (:action sense_s1
  :parameters ( ?auv - auv ?t - target)
  :precondition (and (not (replanned)) (navigated ?auv) (not (env_sensed)) (top s1) (do_sense ?auv ?t s1))
  :effect (and (env_sensed) (detected ?t) (not (do_sense ?auv ?t s1)) (not (top s1)) (top s0)))
 (:action sense_s2
  :parameters ( ?auv - auv ?t - target)
  :precondition (and (not (replanned)) (navigated ?auv) (not (env_sensed)) (top s2) (do_sense ?auv ?t s2))
  :effect (and (env_sensed) (detected ?t) (not (do_sense ?auv ?t s2)) (not (top s2)) (top s1)))
 (:action sense_s3
  :parameters ( ?auv - auv ?t - target)
  :precondition (and (not (replanned)) (navigated ?auv) (not (env_sensed)) (top s3) (do_sense ?auv ?t s3))
  :effect (and (env_sensed) (detected ?t) (not (do_sense ?auv ?t s3)) (not (top s3)) (top s2)))
 (:action approach_s1
  :parameters ( ?t - target)
  :precondition (and (not (replanned)) (detected ?t) (not (approached ?t)) (top s1) (do_approach ?t s1))
  :effect (and (approached ?t) (not (do_approach ?t s1)) (not (top s1)) (top s0)))
 (:action approach_s2
  :parameters ( ?t - target)
  :precondition (and (not (replanned)) (detected ?t) (not (approached ?t)) (top s2) (do_approach ?t s2))
  :effect (and (approached ?t) (not (do_approach ?t s2)) (not (top s2)) (top s1)))
 (:action approach_s3
  :parameters ( ?t - target)
  :precondition (and (not (replanned)) (detected ?t) (not (approached ?t)) (top s3) (do_approach ?t s3))
  :effect (and (approached ?t) (not (do_approach ?t s3)) (not (top s3)) (top s2)))
 (:action capture_s1
  :parameters ( ?t - target)
  :precondition (and (not (replanned)) (approached ?t) (top s1) (do_capture ?t s1))
  :effect (and (captured ?t) (not (do_capture ?t s1)) (not (top s1)) (top s0)))
 (:action capture_s2
  :parameters ( ?t - target)
  :precondition (and (not (replanned)) (approached ?t) (top s2) (do_capture ?t s2))
  :effect (and (captured ?t) (not (do_capture ?t s2)) (not (top s2)) (top s1)))
 (:action capture_s3
  :parameters ( ?t - target)
  :precondition (and (not (replanned)) (approached ?t) (top s3) (do_capture ?t s3))
  :effect (and (captured ?t) (not (do_capture ?t s3)) (not (top s3)) (top s2)))
 (:action report_s1
  :parameters ( ?t - target)
  :precondition (and (not (replanned)) (captured ?t) (top s1) (do_report ?t s1))
  :effect (and (reported ?t) (not (do_report ?t s1)) (not (top s1)) (top s0)))
 (:action report_s2
  :parameters ( ?t - target)
  :precondition (and (not (replanned)) (captured ?t) (top s2) (do_report ?t s2))
  :effect (and (reported ?t) (not (do_report ?t s2)) (not (top s2)) (top s1)))
 (:action report_s3
  :parameters ( ?t - target)
  :precondition (and (not (replanned)) (captured ?t) (top s3) (do_report ?t s3))
  :effect (and (reported ?t) (not (do_report ?t s3)) (not (top s3)) (top s2)))
 (:action rescue_s1
  :parameters ( ?auv - auv)
  :precondition (and (replanned) (top s1) (do_rescue ?auv s1))
  :effect (and (rescued ?auv) (not (do_rescue ?auv s1)) (not (top s1)) (top s0)))
 (:action rescue_s2
  :parameters ( ?auv - auv)
  :precondition (and (replanned) (top s2) (do_rescue ?auv s2))
  :effect (and (rescued ?auv) (not (do_rescue ?auv s2)) (not (top s2)) (top s1)))
 (:action rescue_s3
  :parameters ( ?auv - auv)
  :precondition (and (replanned) (top s3) (do_rescue ?auv s3))
  :effect (and (rescued ?auv) (not (do_rescue ?auv s3)) (not (top s3)) (top s2)))
 (:action method_mission_recover_s1
  :parameters ( ?t - target)
  :precondition (and (replanned) (top s1) (task_mission ?t s1))
  :effect (and (not (task_mission ?t s1)) (task_recover s1)))
 (:action method_mission_recover_s2
  :parameters ( ?t - target)
  :precondition (and (replanned) (top s2) (task_mission ?t s2))
  :effect (and (not (task_mission ?t s2)) (task_recover s2)))
 (:action method_mission_recover_s3
  :parameters ( ?t - target)
  :precondition (and (replanned) (top s3) (task_mission ?t s3))
  :effect (and (not (task_mission ?t s3)) (task_recover s3)))
 (:action method_mission_survey_s1
  :parameters ( ?t - target)
  :precondition (and (not (replanned)) (detected ?t) (top s1) (task_mission ?t s1))
  :effect (and (not (task_mission ?t s1)) (task_survey ?t s1)))
 (:action method_mission_survey_s2
  :parameters ( ?t - target)
  :precondition (and (not (replanned)) (detected ?t) (top s2) (task_mission ?t s2))
  :effect (and (not (task_mission ?t s2)) (task_survey ?t s2)))
 (:action method_mission_survey_s3
  :parameters ( ?t - target)
  :precondition (and (not (replanned)) (detected ?t) (top s3) (task_mission ?t s3))
  :effect (and (not (task_mission ?t s3)) (task_survey ?t s3)))
 (:action method_mission_search_s1
  :parameters ( ?t - target)
  :precondition (and (not (replanned)) (not (detected ?t)) (top s1) (task_mission ?t s1))
  :effect (and (not (task_mission ?t s1)) (task_survey ?t s1) (task_search ?t s2) (not (top s1)) (top s2)))
 (:action method_mission_search_s2
  :parameters ( ?t - target)
  :precondition (and (not (replanned)) (not (detected ?t)) (top s2) (task_mission ?t s2))
  :effect (and (not (task_mission ?t s2)) (task_survey ?t s2) (task_search ?t s3) (not (top s2)) (top s3)))
 (:action method_search_seen_s1
  :parameters ( ?t - target)
  :precondition (and (detected ?t) (top s1) (task_search ?t s1))
  :effect (and (not (task_search ?t s1)) (not (top s1)) (top s0)))
 (:action method_search_seen_s2
  :parameters ( ?t - target)
  :precondition (and (detected ?t) (top s2) (task_search ?t s2))
  :effect (and (not (task_search ?t s2)) (not (top s2)) (top s1)))
 (:action method_search_seen_s3
  :parameters ( ?t - target)
  :precondition (and (detected ?t) (top s3) (task_search ?t s3))
  :effect (and (not (task_search ?t s3)) (not (top s3)) (top s2)))
 (:action method_search_explore_s1
  :parameters ( ?t - target ?a - area ?auv - auv)
  :precondition (and (not (detected ?t)) (not (explored ?a)) (top s1) (task_search ?t s1))
  :effect (and (not (task_search ?t s1)) (do_sense ?auv ?t s1) (task_explore ?a s2) (not (top s1)) (top s2)))
 (:action method_search_explore_s2
  :parameters ( ?t - target ?a - area ?auv - auv)
  :precondition (and (not (detected ?t)) (not (explored ?a)) (top s2) (task_search ?t s2))
  :effect (and (not (task_search ?t s2)) (do_sense ?auv ?t s2) (task_explore ?a s3) (not (top s2)) (top s3)))
 (:action method_look_seen_s1
  :parameters ( ?t - target ?area - area)
  :precondition (and (detected ?t) (top s1) (task_look ?t ?area s1))
  :effect (and (not (task_look ?t ?area s1)) (task_explore ?area s1)))
 (:action method_look_seen_s2
  :parameters ( ?t - target ?area - area)
  :precondition (and (detected ?t) (top s2) (task_look ?t ?area s2))
  :effect (and (not (task_look ?t ?area s2)) (task_explore ?area s2)))
 (:action method_look_seen_s3
  :parameters ( ?t - target ?area - area)
  :precondition (and (detected ?t) (top s3) (task_look ?t ?area s3))
  :effect (and (not (task_look ?t ?area s3)) (task_explore ?area s3)))
 (:action method_look_explore_s1
  :parameters ( ?t - target ?area - area ?auv - auv)
  :precondition (and (not (detected ?t)) (not (explored ?area)) (top s1) (task_look ?t ?area s1))
  :effect (and (not (task_look ?t ?area s1)) (do_sense ?auv ?t s1) (task_explore ?area s2) (not (top s1)) (top s2)))
 (:action method_look_explore_s2
  :parameters ( ?t - target ?area - area ?auv - auv)
  :precondition (and (not (detected ?t)) (not (explored ?area)) (top s2) (task_look ?t ?area s2))
  :effect (and (not (task_look ?t ?area s2)) (do_sense ?auv ?t s2) (task_explore ?area s3) (not (top s2)) (top s3)))
 (:action method_look_elsewhere_s1
  :parameters ( ?t - target ?area - area)
  :precondition (and (not (detected ?t)) (explored ?area) (top s1) (task_look ?t ?area s1))
  :effect (and (not (task_look ?t ?area s1)) (task_search ?t s1)))
 (:action method_look_elsewhere_s2
  :parameters ( ?t - target ?area - area)
  :precondition (and (not (detected ?t)) (explored ?area) (top s2) (task_look ?t ?area s2))
  :effect (and (not (task_look ?t ?area s2)) (task_search ?t s2)))
 (:action method_look_elsewhere_s3
  :parameters ( ?t - target ?area - area)
  :precondition (and (not (detected ?t)) (explored ?area) (top s3) (task_look ?t ?area s3))
  :effect (and (not (task_look ?t ?area s3)) (task_search ?t s3)))
 (:action method_explore_navigate_s1
  :parameters ( ?area - area ?auv - auv)
  :precondition (and (not (explored ?area)) (top s1) (task_explore ?area s1))
  :effect (and (not (task_explore ?area s1)) (do_navigate ?auv ?area s1)))
 (:action method_explore_navigate_s2
  :parameters ( ?area - area ?auv - auv)
  :precondition (and (not (explored ?area)) (top s2) (task_explore ?area s2))
  :effect (and (not (task_explore ?area s2)) (do_navigate ?auv ?area s2)))
 (:action method_explore_navigate_s3
  :parameters ( ?area - area ?auv - auv)
  :precondition (and (not (explored ?area)) (top s3) (task_explore ?area s3))
  :effect (and (not (task_explore ?area s3)) (do_navigate ?auv ?area s3)))
 (:action method_explore_done_s1
  :parameters ( ?area - area)
  :precondition (and (explored ?area) (top s1) (task_explore ?area s1))
  :effect (and (not (task_explore ?area s1)) (not (top s1)) (top s0)))
 (:action method_explore_done_s2
  :parameters ( ?area - area)
  :precondition (and (explored ?area) (top s2) (task_explore ?area s2))
  :effect (and (not (task_explore ?area s2)) (not (top s2)) (top s1)))
 (:action method_explore_done_s3
  :parameters ( ?area - area)
  :precondition (and (explored ?area) (top s3) (task_explore ?area s3))
  :effect (and (not (task_explore ?area s3)) (not (top s3)) (top s2)))
 (:action method_survey_full_s1
  :parameters ( ?t - target)
  :precondition (and (not (approached ?t)) (top s1) (task_survey ?t s1))
  :effect (and (not (task_survey ?t s1)) (do_report ?t s1) (do_capture ?t s2) (do_approach ?t s3) (not (top s1)) (top s3)))
 (:action method_survey_close_s1
  :parameters ( ?t - target)
  :precondition (and (approached ?t) (not (captured ?t)) (top s1) (task_survey ?t s1))
  :effect (and (not (task_survey ?t s1)) (do_report ?t s1) (do_capture ?t s2) (not (top s1)) (top s2)))
 (:action method_survey_close_s2
  :parameters ( ?t - target)
  :precondition (and (approached ?t) (not (captured ?t)) (top s2) (task_survey ?t s2))
  :effect (and (not (task_survey ?t s2)) (do_report ?t s2) (do_capture ?t s3) (not (top s2)) (top s3)))
 (:action method_survey_captured_s1
  :parameters ( ?t - target)
  :precondition (and (captured ?t) (not (reported ?t)) (top s1) (task_survey ?t s1))
  :effect (and (not (task_survey ?t s1)) (do_report ?t s1)))
 (:action method_survey_captured_s2
  :parameters ( ?t - target)
  :precondition (and (captured ?t) (not (reported ?t)) (top s2) (task_survey ?t s2))
  :effect (and (not (task_survey ?t s2)) (do_report ?t s2)))
 (:action method_survey_captured_s3
  :parameters ( ?t - target)
  :precondition (and (captured ?t) (not (reported ?t)) (top s3) (task_survey ?t s3))
  :effect (and (not (task_survey ?t s3)) (do_report ?t s3)))
 (:action method_reach_done_s1
  :parameters ( ?t - target)
  :precondition (and (approached ?t) (top s1) (task_reach ?t s1))
  :effect (and (not (task_reach ?t s1)) (not (top s1)) (top s0)))
 (:action method_reach_done_s2
  :parameters ( ?t - target)
  :precondition (and (approached ?t) (top s2) (task_reach ?t s2))
  :effect (and (not (task_reach ?t s2)) (not (top s2)) (top s1)))
 (:action method_reach_done_s3
  :parameters ( ?t - target)
  :precondition (and (approached ?t) (top s3) (task_reach ?t s3))
  :effect (and (not (task_reach ?t s3)) (not (top s3)) (top s2)))
 (:action method_reach_approach_s1
  :parameters ( ?t - target)
  :precondition (and (detected ?t) (not (approached ?t)) (top s1) (task_reach ?t s1))
  :effect (and (not (task_reach ?t s1)) (do_approach ?t s1)))
 (:action method_reach_approach_s2
  :parameters ( ?t - target)
  :precondition (and (detected ?t) (not (approached ?t)) (top s2) (task_reach ?t s2))
  :effect (and (not (task_reach ?t s2)) (do_approach ?t s2)))
 (:action method_reach_approach_s3
  :parameters ( ?t - target)
  :precondition (and (detected ?t) (not (approached ?t)) (top s3) (task_reach ?t s3))
  :effect (and (not (task_reach ?t s3)) (do_approach ?t s3)))
 (:action method_reach_search_s1
  :parameters ( ?t - target)
  :precondition (and (not (detected ?t)) (top s1) (task_reach ?t s1))
  :effect (and (not (task_reach ?t s1)) (do_approach ?t s1) (task_search ?t s2) (not (top s1)) (top s2)))
 (:action method_reach_search_s2
  :parameters ( ?t - target)
  :precondition (and (not (detected ?t)) (top s2) (task_reach ?t s2))
  :effect (and (not (task_reach ?t s2)) (do_approach ?t s2) (task_search ?t s3) (not (top s2)) (top s3)))
 (:action method_survey_done_s1
  :parameters ( ?t - target)
  :precondition (and (reported ?t) (top s1) (task_survey ?t s1))
  :effect (and (not (task_survey ?t s1)) (not (top s1)) (top s0)))
 (:action method_survey_done_s2
  :parameters ( ?t - target)
  :precondition (and (reported ?t) (top s2) (task_survey ?t s2))
  :effect (and (not (task_survey ?t s2)) (not (top s2)) (top s1)))
 (:action method_survey_done_s3
  :parameters ( ?t - target)
  :precondition (and (reported ?t) (top s3) (task_survey ?t s3))
  :effect (and (not (task_survey ?t s3)) (not (top s3)) (top s2)))
 (:action method_recover_rescue_s1
  :parameters ( ?auv - auv)
  :precondition (and (replanned) (top s1) (task_recover s1))
  :effect (and (not (task_recover s1)) (do_rescue ?auv s1)))
 (:action method_recover_rescue_s2
  :parameters ( ?auv - auv)
  :precondition (and (replanned) (top s2) (task_recover s2))
  :effect (and (not (task_recover s2)) (do_rescue ?auv s2)))
 (:action method_recover_rescue_s3
  :parameters ( ?auv - auv)
  :precondition (and (replanned) (top s3) (task_recover s3))
  :effect (and (not (task_recover s3)) (do_rescue ?auv s3)))
)
