; C and D rest on each other, so neither is ever clear (flaw: an unreachable object).
(define (problem tower-cycle)
  (:domain blocksworld)
  (:objects A B C D - block)
  (:init (ontable A) (ontable B) (clear A) (clear B) (handempty)
         (on C D) (on D C))
  (:goal (and (on A B) (ontable C))))
