"""Jobs: the queue port, the lease, the worker loop and its two backends (the database, Dramatiq).

A job is ``(run_id, attempt)``; the database is the record and a queue only delivers. The local
backend (local.LocalQueue, workers.worker_loop, pool.WorkerPool) pulls queued rows; the Dramatiq
backend (dramatiq_backend, dramatiq_worker) pushes messages to actors. Both run process.process_run.
"""
