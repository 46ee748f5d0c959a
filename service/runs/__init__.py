"""Runs: the state machine, the API endpoints and the queries behind them."""
