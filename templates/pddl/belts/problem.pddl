; Two lines, each a belt a0 -> a1 -> a2 and b0 -> b1 -> b2 with its press at the end.
(define (problem belts-1)
  (:domain belts)
  (:objects a0 a1 a2 b0 b1 b2 - station x y - part)
  (:init (belt a0 a1) (belt a1 a2) (belt b0 b1) (belt b1 b2)
         (press a2) (press b2) (at x a0) (at y b0))
  (:goal (and (finished x) (finished y))))
