; No action unloads a parcel: `at` is still added, by drive, but for vans only. Parcels carried by vans over roads of given lengths; a drive costs the road's length
; (a static numeric function, as the action-costs requirement writes costs).
(define (domain roads)
  (:requirements :typing :action-costs)
  (:types place locatable - object vehicle parcel - locatable)
  (:predicates (road ?a ?b - place) (at ?x - locatable ?p - place)
               (loaded ?c - parcel ?v - vehicle))
  (:functions (road-length ?a ?b - place) - number (total-cost) - number)
  (:action drive
    :parameters (?v - vehicle ?a ?b - place)
    :precondition (and (at ?v ?a) (road ?a ?b))
    :effect (and (not (at ?v ?a)) (at ?v ?b) (increase (total-cost) (road-length ?a ?b))))
  (:action load
    :parameters (?c - parcel ?v - vehicle ?p - place)
    :precondition (and (at ?c ?p) (at ?v ?p))
    :effect (and (not (at ?c ?p)) (loaded ?c ?v) (increase (total-cost) 1)))
  )
