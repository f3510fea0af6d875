"""`va2pddl serve`: the planning service of editors and clients (issue 12).

app.py answers HTTP (Starlette, served by uvicorn); jobs.py runs each request in a worker
process of its own, a bounded number at once, and kills it with its planners when the
request is cancelled, times out or the server stops; worker.py is that process.
"""
