; Ball3 is nowhere: in no room and in no gripper (flaw: an unreachable object).
(define (problem gripper-3)
  (:domain gripper)
  (:objects roomA roomB Ball1 Ball2 Ball3 left right)
  (:init (room roomA) (room roomB)
         (ball Ball1) (ball Ball2) (ball Ball3)
         (gripper left) (gripper right) (free left) (free right)
         (at-robby roomA) (at Ball1 roomA) (at Ball2 roomA))
  (:goal (and (at Ball1 roomB) (at Ball2 roomB) (at Ball3 roomB))))
