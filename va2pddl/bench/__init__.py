"""Benchmark families and runners (they sit on top of the api)."""
