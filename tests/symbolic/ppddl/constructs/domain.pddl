;; Every construct of tamp's PPDDL subset in one small domain (written for tamp's tests).
(define (domain depot-ppddl)
  (:requirements :typing :equality :negative-preconditions :disjunctive-preconditions
                 :universal-preconditions :existential-preconditions :conditional-effects
                 :probabilistic-effects :rewards)
  (:types truck van - vehicle vehicle place - object)
  (:constants depot - place)
  (:predicates (at ?v - vehicle ?p - place) (loaded ?v - vehicle) (delivered ?v - vehicle)
               (open ?p - place) (alarm))
  (:action open-place
    :parameters (?p - place)
    :precondition (and (not (open ?p)) (exists (?v - vehicle) (at ?v depot)))
    :effect (and (open ?p) (decrease (reward) 2)))
  (:action load
    :parameters (?v - vehicle)
    :precondition (and (at ?v depot) (not (loaded ?v)) (not (delivered ?v)))
    :effect (probabilistic 3/4 (loaded ?v)))
  (:action drive
    :parameters (?v - vehicle ?from ?to - place)
    :precondition (and (at ?v ?from) (not (= ?from ?to)) (imply (loaded ?v) (open ?to)))
    :effect (and (not (at ?v ?from))
                 (probabilistic 0.9 (and (at ?v ?to)
                                         (when (and (loaded ?v) (not (= ?to depot))) (and (delivered ?v) (not (loaded ?v)))))
                                0.1 (probabilistic 1/2 (and (at ?v depot) (decrease (reward) 4))
                                                   1/2 (and (at ?v ?from) (alarm))))))
  (:action reset
    :precondition (alarm)
    :effect (and (not (alarm)) (decrease (reward) 3)
                 (forall (?w - vehicle) (when (not (delivered ?w)) (and (not (loaded ?w)))))))
)
