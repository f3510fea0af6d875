; Logistics-like, typed, with action costs: trucks drive within a city, airplanes fly
; between airports, and packages ride in either. Flying costs more than driving.
(define (domain logistics)
  (:requirements :strips :typing :action-costs)
  (:types truck airplane package - vehicle-or-package
          airport - place
          vehicle-or-package place city)
  (:predicates (in-city ?l - place ?c - city)
               (at ?x - vehicle-or-package ?l - place)
               (in-truck ?p - package ?t - truck)
               (in-plane ?p - package ?a - airplane))
  (:functions (total-cost) - number)

  (:action load-truck
    :parameters (?p - package ?t - truck ?l - place)
    :precondition (and (at ?t ?l) (at ?p ?l))
    :effect (and (in-truck ?p ?t) (not (at ?p ?l)) (increase (total-cost) 1)))

  (:action unload-truck
    :parameters (?p - package ?t - truck ?l - place)
    :precondition (and (at ?t ?l) (in-truck ?p ?t))
    :effect (and (at ?p ?l) (not (in-truck ?p ?t)) (increase (total-cost) 1)))

  (:action load-plane
    :parameters (?p - package ?a - airplane ?l - airport)
    :precondition (and (at ?a ?l) (at ?p ?l))
    :effect (and (in-plane ?p ?a) (not (at ?p ?l)) (increase (total-cost) 1)))

  (:action unload-plane
    :parameters (?p - package ?a - airplane ?l - airport)
    :precondition (and (at ?a ?l) (in-plane ?p ?a))
    :effect (and (at ?p ?l) (not (in-plane ?p ?a)) (increase (total-cost) 1)))

  (:action drive
    :parameters (?t - truck ?from - place ?to - place ?c - city)
    :precondition (and (at ?t ?from) (in-city ?from ?c) (in-city ?to ?c))
    :effect (and (at ?t ?to) (not (at ?t ?from)) (increase (total-cost) 2)))

  (:action fly
    :parameters (?a - airplane ?from - airport ?to - airport)
    :precondition (at ?a ?from)
    :effect (and (at ?a ?to) (not (at ?a ?from)) (increase (total-cost) 5))))
