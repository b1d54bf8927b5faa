"""Many runs on one engine (``engine``: cases, a Dask client, progress): ``sweep``, ``compare``, ``recovery`` and
``reproduce``. Failures are rows, never crashes."""
