(define (domain mission1-phase5-task-htn-strips-domain)
 (:requirements :strips :typing :negative-preconditions)
 (:types auv area target slot)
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
             (succ ?lower - slot ?upper - slot)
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
 (:action navigate
  :parameters ( ?auv - auv ?area - area ?slot_ - slot ?below_ - slot)
  :precondition (and (not (replanned)) (not (explored ?area)) (top ?slot_) (succ ?below_ ?slot_) (do_navigate ?auv ?area ?slot_))
  :effect (and (navigated ?auv) (explored ?area) (not (env_sensed)) (not (do_navigate ?auv ?area ?slot_)) (not (top ?slot_)) (top ?below_)))
 (:action sense
  :parameters ( ?auv - auv ?t - target ?slot_ - slot ?below_ - slot)
  :precondition (and (not (replanned)) (navigated ?auv) (not (env_sensed)) (top ?slot_) (succ ?below_ ?slot_) (do_sense ?auv ?t ?slot_))
  :effect (and (env_sensed) (detected ?t) (not (do_sense ?auv ?t ?slot_)) (not (top ?slot_)) (top ?below_)))
 (:action approach
  :parameters ( ?t - target ?slot_ - slot ?below_ - slot)
  :precondition (and (not (replanned)) (detected ?t) (not (approached ?t)) (top ?slot_) (succ ?below_ ?slot_) (do_approach ?t ?slot_))
  :effect (and (approached ?t) (not (do_approach ?t ?slot_)) (not (top ?slot_)) (top ?below_)))
 (:action capture
  :parameters ( ?t - target ?slot_ - slot ?below_ - slot)
  :precondition (and (not (replanned)) (approached ?t) (top ?slot_) (succ ?below_ ?slot_) (do_capture ?t ?slot_))
  :effect (and (captured ?t) (not (do_capture ?t ?slot_)) (not (top ?slot_)) (top ?below_)))
 (:action report
  :parameters ( ?t - target ?slot_ - slot ?below_ - slot)
  :precondition (and (not (replanned)) (captured ?t) (top ?slot_) (succ ?below_ ?slot_) (do_report ?t ?slot_))
  :effect (and (reported ?t) (not (do_report ?t ?slot_)) (not (top ?slot_)) (top ?below_)))
 (:action rescue
  :parameters ( ?auv - auv ?slot_ - slot ?below_ - slot)
  :precondition (and (replanned) (top ?slot_) (succ ?below_ ?slot_) (do_rescue ?auv ?slot_))
  :effect (and (rescued ?auv) (not (do_rescue ?auv ?slot_)) (not (top ?slot_)) (top ?below_)))
 (:action method_mission_recover
  :parameters ( ?t - target ?slot_ - slot)
  :precondition (and (replanned) (top ?slot_) (task_mission ?t ?slot_))
  :effect (and (not (task_mission ?t ?slot_)) (task_recover ?slot_)))
 (:action method_mission_survey
  :parameters ( ?t - target ?slot_ - slot)
  :precondition (and (not (replanned)) (detected ?t) (top ?slot_) (task_mission ?t ?slot_))
  :effect (and (not (task_mission ?t ?slot_)) (task_survey ?t ?slot_)))
 (:action method_mission_search
  :parameters ( ?t - target ?slot_ - slot ?n1_ - slot)
  :precondition (and (not (replanned)) (not (detected ?t)) (top ?slot_) (task_mission ?t ?slot_) (succ ?slot_ ?n1_))
  :effect (and (not (task_mission ?t ?slot_)) (task_survey ?t ?slot_) (task_search ?t ?n1_) (not (top ?slot_)) (top ?n1_)))
 (:action method_search_seen
  :parameters ( ?t - target ?slot_ - slot ?below_ - slot)
  :precondition (and (detected ?t) (top ?slot_) (task_search ?t ?slot_) (succ ?below_ ?slot_))
  :effect (and (not (task_search ?t ?slot_)) (not (top ?slot_)) (top ?below_)))
 (:action method_search_explore
  :parameters ( ?t - target ?a - area ?auv - auv ?slot_ - slot ?n1_ - slot)
  :precondition (and (not (detected ?t)) (not (explored ?a)) (top ?slot_) (task_search ?t ?slot_) (succ ?slot_ ?n1_))
  :effect (and (not (task_search ?t ?slot_)) (do_sense ?auv ?t ?slot_) (task_explore ?a ?n1_) (not (top ?slot_)) (top ?n1_)))
 (:action method_look_seen
  :parameters ( ?t - target ?area - area ?slot_ - slot)
  :precondition (and (detected ?t) (top ?slot_) (task_look ?t ?area ?slot_))
  :effect (and (not (task_look ?t ?area ?slot_)) (task_explore ?area ?slot_)))
 (:action method_look_explore
  :parameters ( ?t - target ?area - area ?auv - auv ?slot_ - slot ?n1_ - slot)
  :precondition (and (not (detected ?t)) (not (explored ?area)) (top ?slot_) (task_look ?t ?area ?slot_) (succ ?slot_ ?n1_))
  :effect (and (not (task_look ?t ?area ?slot_)) (do_sense ?auv ?t ?slot_) (task_explore ?area ?n1_) (not (top ?slot_)) (top ?n1_)))
 (:action method_look_elsewhere
  :parameters ( ?t - target ?area - area ?slot_ - slot)
  :precondition (and (not (detected ?t)) (explored ?area) (top ?slot_) (task_look ?t ?area ?slot_))
  :effect (and (not (task_look ?t ?area ?slot_)) (task_search ?t ?slot_)))
 (:action method_explore_navigate
  :parameters ( ?area - area ?auv - auv ?slot_ - slot)
  :precondition (and (not (explored ?area)) (top ?slot_) (task_explore ?area ?slot_))
  :effect (and (not (task_explore ?area ?slot_)) (do_navigate ?auv ?area ?slot_)))
 (:action method_explore_done
  :parameters ( ?area - area ?slot_ - slot ?below_ - slot)
  :precondition (and (explored ?area) (top ?slot_) (task_explore ?area ?slot_) (succ ?below_ ?slot_))
  :effect (and (not (task_explore ?area ?slot_)) (not (top ?slot_)) (top ?below_)))
 (:action method_survey_full
  :parameters ( ?t - target ?slot_ - slot ?n1_ - slot ?n2_ - slot)
  :precondition (and (not (approached ?t)) (top ?slot_) (task_survey ?t ?slot_) (succ ?slot_ ?n1_) (succ ?n1_ ?n2_))
  :effect (and (not (task_survey ?t ?slot_)) (do_report ?t ?slot_) (do_capture ?t ?n1_) (do_approach ?t ?n2_) (not (top ?slot_)) (top ?n2_)))
 (:action method_survey_close
  :parameters ( ?t - target ?slot_ - slot ?n1_ - slot)
  :precondition (and (approached ?t) (not (captured ?t)) (top ?slot_) (task_survey ?t ?slot_) (succ ?slot_ ?n1_))
  :effect (and (not (task_survey ?t ?slot_)) (do_report ?t ?slot_) (do_capture ?t ?n1_) (not (top ?slot_)) (top ?n1_)))
 (:action method_survey_captured
  :parameters ( ?t - target ?slot_ - slot)
  :precondition (and (captured ?t) (not (reported ?t)) (top ?slot_) (task_survey ?t ?slot_))
  :effect (and (not (task_survey ?t ?slot_)) (do_report ?t ?slot_)))
 (:action method_reach_done
  :parameters ( ?t - target ?slot_ - slot ?below_ - slot)
  :precondition (and (approached ?t) (top ?slot_) (task_reach ?t ?slot_) (succ ?below_ ?slot_))
  :effect (and (not (task_reach ?t ?slot_)) (not (top ?slot_)) (top ?below_)))
 (:action method_reach_approach
  :parameters ( ?t - target ?slot_ - slot)
  :precondition (and (detected ?t) (not (approached ?t)) (top ?slot_) (task_reach ?t ?slot_))
  :effect (and (not (task_reach ?t ?slot_)) (do_approach ?t ?slot_)))
 (:action method_reach_search
  :parameters ( ?t - target ?slot_ - slot ?n1_ - slot)
  :precondition (and (not (detected ?t)) (top ?slot_) (task_reach ?t ?slot_) (succ ?slot_ ?n1_))
  :effect (and (not (task_reach ?t ?slot_)) (do_approach ?t ?slot_) (task_search ?t ?n1_) (not (top ?slot_)) (top ?n1_)))
 (:action method_survey_done
  :parameters ( ?t - target ?slot_ - slot ?below_ - slot)
  :precondition (and (reported ?t) (top ?slot_) (task_survey ?t ?slot_) (succ ?below_ ?slot_))
  :effect (and (not (task_survey ?t ?slot_)) (not (top ?slot_)) (top ?below_)))
 (:action method_recover_rescue
  :parameters ( ?auv - auv ?slot_ - slot)
  :precondition (and (replanned) (top ?slot_) (task_recover ?slot_))
  :effect (and (not (task_recover ?slot_)) (do_rescue ?auv ?slot_)))
)
