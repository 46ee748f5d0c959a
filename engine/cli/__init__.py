"""The engine's commands of ``spinaxis``: run, analyze, validate and engine compile.

They run on this machine with the engine alone (no web server, database or service code); the
dispatcher, service/cli/main.py, puts them beside the service's commands.
"""
