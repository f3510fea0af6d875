"""PDDL with action costs: the UP problem (build.py) and its text (write.py, or text.py
without UP for the commands that must start at once), and reading PDDL (read.py).

Nothing is imported here: UP's modules cost a third of a second and more to import."""
