"""Runs: the state machine, the queries and the read paths behind the runs API."""
