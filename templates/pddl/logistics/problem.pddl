; Two cities, each with an office, an airport and a truck; one airplane.
; Parcel1 goes from office1 to office2, Parcel2 from airport2 to office2.
(define (problem two-cities)
  (:domain logistics)
  (:objects city1 city2 - city
            office1 office2 - place
            airport1 airport2 - airport
            truck1 truck2 - truck
            plane1 - airplane
            Parcel1 Parcel2 - package)
  (:init (in-city office1 city1) (in-city airport1 city1)
         (in-city office2 city2) (in-city airport2 city2)
         (at truck1 airport1) (at truck2 office2) (at plane1 airport2)
         (at Parcel1 office1) (at Parcel2 airport2))
  (:goal (and (at Parcel1 office2) (at Parcel2 office2))))
