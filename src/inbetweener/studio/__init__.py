"""The local web studio (SPEC: the paper's curve reader and function switches, in a browser).

A starlette application (:mod:`.app`) serves a plain HTML/CSS/JavaScript page
(``static/``, no build step, nothing fetched from elsewhere) and a small JSON API
(:mod:`.api`) through which the core computes every curve and frame the page shows
(:mod:`.geometry`, :mod:`.preview`, :mod:`.live`). :mod:`.workspace` reads and saves scene
files and keeps the autosave journal; :mod:`.security` guards hosts, origins, sizes and
paths; :mod:`.jobs` runs exports. :mod:`.server` starts it all (``inbetweener studio``).

Importing this package needs neither starlette nor uvicorn; :mod:`.app` and :mod:`.server`
import them.
"""
