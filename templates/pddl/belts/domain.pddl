; Parts ride one-way belts from station to station and are finished at a press.
; A belt runs from ?a to ?b only; nothing carries a part back against the belt.
(define (domain belts)
  (:requirements :strips :typing)
  (:types station part)
  (:predicates (belt ?a ?b - station) (press ?s - station)
               (at ?p - part ?s - station) (finished ?p - part))
  (:action ride
    :parameters (?p - part ?a ?b - station)
    :precondition (and (at ?p ?a) (belt ?a ?b))
    :effect (and (not (at ?p ?a)) (at ?p ?b)))
  (:action finish
    :parameters (?p - part ?s - station)
    :precondition (and (at ?p ?s) (press ?s))
    :effect (finished ?p)))
