; Build the tower A on B on C from blocks that lie on the table.
(define (problem tower-3)
  (:domain blocksworld)
  (:objects A B C - block)
  (:init (ontable A) (ontable B) (ontable C)
         (clear A) (clear B) (clear C) (handempty))
  (:goal (and (on A B) (on B C))))
