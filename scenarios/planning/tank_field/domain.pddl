;; The paper's tank field as a risk-sensitive planning domain (riskplan's shipped example).
;; Costs are minutes at nominal speed. Risky edges (the quad tank's narrow passage, and less so
;; the way around it) carry a collision probability; a collision costs a recovery delay.
;; Inspections succeed with probability 0.9 and are retried on failure.
(define (domain tank-field)
  (:requirements :typing :probabilistic-effects :fluents)
  (:types vehicle waypoint target)
  (:constants start large-tank quad-passage quad-around tank-pair platform tank-clone small-tank - waypoint)
  (:predicates (at ?v - vehicle ?w - waypoint) (inspection-point ?t - target ?w - waypoint)
               (inspected ?t - target))
  (:functions (total-cost))
  (:action inspect
    :parameters (?v - vehicle ?t - target ?w - waypoint)
    :precondition (and (at ?v ?w) (inspection-point ?t ?w) (not (inspected ?t)))
    :effect (and (increase (total-cost) 1.5) (probabilistic 0.9 (inspected ?t))))
  (:action move-start-to-large-tank
    :parameters (?v - vehicle)
    :precondition (at ?v start)
    :effect (and (not (at ?v start)) (at ?v large-tank)
                 (increase (total-cost) 2.0)))
  (:action move-large-tank-to-start
    :parameters (?v - vehicle)
    :precondition (at ?v large-tank)
    :effect (and (not (at ?v large-tank)) (at ?v start)
                 (increase (total-cost) 2.0)))
  (:action move-large-tank-to-quad-passage
    :parameters (?v - vehicle)
    :precondition (at ?v large-tank)
    :effect (and (not (at ?v large-tank)) (at ?v quad-passage)
                 (increase (total-cost) 1.0)
                 (probabilistic 0.15 (increase (total-cost) 5))))
  (:action move-quad-passage-to-large-tank
    :parameters (?v - vehicle)
    :precondition (at ?v quad-passage)
    :effect (and (not (at ?v quad-passage)) (at ?v large-tank)
                 (increase (total-cost) 1.0)
                 (probabilistic 0.15 (increase (total-cost) 5))))
  (:action move-quad-passage-to-small-tank
    :parameters (?v - vehicle)
    :precondition (at ?v quad-passage)
    :effect (and (not (at ?v quad-passage)) (at ?v small-tank)
                 (increase (total-cost) 1.0)
                 (probabilistic 0.15 (increase (total-cost) 5))))
  (:action move-small-tank-to-quad-passage
    :parameters (?v - vehicle)
    :precondition (at ?v small-tank)
    :effect (and (not (at ?v small-tank)) (at ?v quad-passage)
                 (increase (total-cost) 1.0)
                 (probabilistic 0.15 (increase (total-cost) 5))))
  (:action move-large-tank-to-quad-around
    :parameters (?v - vehicle)
    :precondition (at ?v large-tank)
    :effect (and (not (at ?v large-tank)) (at ?v quad-around)
                 (increase (total-cost) 1.8)
                 (probabilistic 0.05 (increase (total-cost) 5))))
  (:action move-quad-around-to-large-tank
    :parameters (?v - vehicle)
    :precondition (at ?v quad-around)
    :effect (and (not (at ?v quad-around)) (at ?v large-tank)
                 (increase (total-cost) 1.8)
                 (probabilistic 0.05 (increase (total-cost) 5))))
  (:action move-quad-around-to-small-tank
    :parameters (?v - vehicle)
    :precondition (at ?v quad-around)
    :effect (and (not (at ?v quad-around)) (at ?v small-tank)
                 (increase (total-cost) 1.8)
                 (probabilistic 0.05 (increase (total-cost) 5))))
  (:action move-small-tank-to-quad-around
    :parameters (?v - vehicle)
    :precondition (at ?v small-tank)
    :effect (and (not (at ?v small-tank)) (at ?v quad-around)
                 (increase (total-cost) 1.8)
                 (probabilistic 0.05 (increase (total-cost) 5))))
  (:action move-large-tank-to-tank-pair
    :parameters (?v - vehicle)
    :precondition (at ?v large-tank)
    :effect (and (not (at ?v large-tank)) (at ?v tank-pair)
                 (increase (total-cost) 1.2)))
  (:action move-tank-pair-to-large-tank
    :parameters (?v - vehicle)
    :precondition (at ?v tank-pair)
    :effect (and (not (at ?v tank-pair)) (at ?v large-tank)
                 (increase (total-cost) 1.2)))
  (:action move-tank-pair-to-platform
    :parameters (?v - vehicle)
    :precondition (at ?v tank-pair)
    :effect (and (not (at ?v tank-pair)) (at ?v platform)
                 (increase (total-cost) 1.6)))
  (:action move-platform-to-tank-pair
    :parameters (?v - vehicle)
    :precondition (at ?v platform)
    :effect (and (not (at ?v platform)) (at ?v tank-pair)
                 (increase (total-cost) 1.6)))
  (:action move-platform-to-tank-clone
    :parameters (?v - vehicle)
    :precondition (at ?v platform)
    :effect (and (not (at ?v platform)) (at ?v tank-clone)
                 (increase (total-cost) 1.6)))
  (:action move-tank-clone-to-platform
    :parameters (?v - vehicle)
    :precondition (at ?v tank-clone)
    :effect (and (not (at ?v tank-clone)) (at ?v platform)
                 (increase (total-cost) 1.6)))
  (:action move-tank-clone-to-small-tank
    :parameters (?v - vehicle)
    :precondition (at ?v tank-clone)
    :effect (and (not (at ?v tank-clone)) (at ?v small-tank)
                 (increase (total-cost) 1.2)))
  (:action move-small-tank-to-tank-clone
    :parameters (?v - vehicle)
    :precondition (at ?v small-tank)
    :effect (and (not (at ?v small-tank)) (at ?v tank-clone)
                 (increase (total-cost) 1.2)))
  (:action move-start-to-tank-pair
    :parameters (?v - vehicle)
    :precondition (at ?v start)
    :effect (and (not (at ?v start)) (at ?v tank-pair)
                 (increase (total-cost) 2.4)))
  (:action move-tank-pair-to-start
    :parameters (?v - vehicle)
    :precondition (at ?v tank-pair)
    :effect (and (not (at ?v tank-pair)) (at ?v start)
                 (increase (total-cost) 2.4)))
  (:action move-start-to-platform
    :parameters (?v - vehicle)
    :precondition (at ?v start)
    :effect (and (not (at ?v start)) (at ?v platform)
                 (increase (total-cost) 3.2)))
  (:action move-platform-to-start
    :parameters (?v - vehicle)
    :precondition (at ?v platform)
    :effect (and (not (at ?v platform)) (at ?v start)
                 (increase (total-cost) 3.2)))
)
