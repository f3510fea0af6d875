; The presses stand at the start of the lines, and the parts downstream of them: each part
; must ride back against its belt. No one added belt brings both back.
(define (problem belts-upstream)
  (:domain belts)
  (:objects a0 a1 a2 b0 b1 b2 - station x y - part)
  (:init (belt a0 a1) (belt a1 a2) (belt b0 b1) (belt b1 b2)
         (press a0) (press b0) (at x a2) (at y b2))
  (:goal (and (finished x) (finished y))))
