; OceanPlan AUV domain: the paper's predicates and its six actions.
; Every mission action is blocked once the replanner raises flag 2 (`replanned`):
; from then on the only applicable action is `rescue`.
(define (domain auv)
  (:requirements :strips :typing :negative-preconditions)
  (:types auv area target)

  (:predicates
    (navigated ?auv - auv)        ; the AUV has been navigated towards an area
    (explored ?area - area)       ; that area has been navigated into
    (env_sensed)                  ; images of the current area have been taken
    (detected ?t - target)        ; the target is in view
    (approached ?t - target)      ; the target is at close distance
    (captured ?t - target)        ; photos of the target were taken
    (reported ?t - target)        ; photos and position were sent to the pilot
    (replanned)                   ; the replanner asked the task planner for help (flag 2)
    (rescued ?auv - auv))         ; the AUV surfaced and sent a rescue signal

  (:action navigate
    :parameters (?auv - auv ?area - area)
    :precondition (and (not (replanned)) (not (explored ?area)))
    :effect (and (navigated ?auv) (explored ?area) (not (env_sensed))))

  ; Optimistic: sensing after navigating is expected to bring the target into view.
  ; The executor checks the effect; when the target is not seen the LLM planner replans.
  (:action sense
    :parameters (?auv - auv ?t - target)
    :precondition (and (not (replanned)) (navigated ?auv) (not (env_sensed)))
    :effect (and (env_sensed) (detected ?t)))

  (:action approach
    :parameters (?t - target)
    :precondition (and (not (replanned)) (detected ?t) (not (approached ?t)))
    :effect (approached ?t))

  (:action capture
    :parameters (?t - target)
    :precondition (and (not (replanned)) (approached ?t))
    :effect (captured ?t))

  (:action report
    :parameters (?t - target)
    :precondition (and (not (replanned)) (captured ?t))
    :effect (reported ?t))

  (:action rescue
    :parameters (?auv - auv)
    :precondition (replanned)
    :effect (rescued ?auv)))
