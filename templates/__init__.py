"""The bundled templates: installed as the package data of `va2pddl.templates`, so that
`va2pddl templates` finds them in a wheel install as in a checkout."""
