"""The HTTP API: the app factory and the routes, one module per resource; the work is done elsewhere."""
