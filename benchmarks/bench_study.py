"""Study app throughput: concurrent participants posting events over loopback HTTP.

    python benchmarks/bench_study.py [--participants 50] [--events 40] [--simulate 16]

Prints accepted events per second, request latency percentiles, and how long a simulated
study (N participants x 3 agents x 2 phases) takes end to end, analysis included.
"""

from __future__ import annotations

import argparse
import secrets
import statistics
import tempfile
import threading
import time
from pathlib import Path

import httpx

from colada.study.analysis import analyze, write_analysis
from colada.study.app import create_app
from colada.study.server import serve_in_thread
from colada.study.simulate import SimClock, simulate_study
from colada.study.store import EventStore


def concurrent_posts(folder: Path, n_participants: int, n_events: int) -> None:
    store = EventStore(folder / "bench.sqlite")
    token = secrets.token_urlsafe(24)
    with serve_in_thread(create_app(store, token)) as url:
        admin = {"Authorization": f"Bearer {token}"}
        tokens = [
            httpx.post(f"{url}/admin/participants", headers=admin).json()["token"]
            for _ in range(n_participants)
        ]
        latencies: list[float] = []
        errors: list[int] = []
        lock = threading.Lock()
        barrier = threading.Barrier(n_participants + 1)

        def run(tok: str) -> None:
            mine = []
            with httpx.Client(base_url=url, headers={"Authorization": f"Bearer {tok}"}) as c:
                barrier.wait()
                for seq in range(1, n_events + 1):
                    body = {"seq": seq, "nonce": secrets.token_hex(12), "type": "focus", "data": {}}
                    t = time.perf_counter()
                    r = c.post("/api/me/events", json=body)
                    mine.append(time.perf_counter() - t)
                    if r.status_code != 200:
                        with lock:
                            errors.append(r.status_code)
            with lock:
                latencies.extend(mine)

        threads = [threading.Thread(target=run, args=(t,)) for t in tokens]
        for t in threads:
            t.start()
        barrier.wait()
        start = time.perf_counter()
        for t in threads:
            t.join()
        wall = time.perf_counter() - start
    stored = len(EventStore(folder / "bench.sqlite").rows("events"))
    q = statistics.quantiles(latencies, n=100)
    print(f"concurrent posts: {n_participants} participants x {n_events} events")
    print(f"  stored {stored}/{n_participants * n_events} events, {len(errors)} errors")
    print(f"  {stored / wall:.0f} events/s over {wall:.2f} s")
    print(
        f"  latency p50 {1e3 * q[49]:.1f} ms, p95 {1e3 * q[94]:.1f} ms, max {1e3 * max(latencies):.1f} ms"
    )


def simulated_study(folder: Path, n: int) -> None:
    clock = SimClock()
    store = EventStore(folder / "sim.sqlite", clock=clock)
    token = secrets.token_urlsafe(24)
    t = time.perf_counter()
    with serve_in_thread(create_app(store, token)) as url:
        result = simulate_study(url, token, clock, n)
    t_sim = time.perf_counter() - t
    t = time.perf_counter()
    write_analysis(analyze(store), folder / "analysis")
    t_an = time.perf_counter() - t
    requests = sum(result.posted.values())
    print(
        f"simulated study: {n} participants, {len(result.sessions)} sessions, {requests} requests"
    )
    print(f"  simulation {t_sim:.2f} s ({requests / t_sim:.0f} requests/s), analysis {t_an:.2f} s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--participants", type=int, default=50)
    parser.add_argument("--events", type=int, default=40)
    parser.add_argument("--simulate", type=int, default=16)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        concurrent_posts(Path(tmp), args.participants, args.events)
        if args.simulate:
            simulated_study(Path(tmp), args.simulate)


if __name__ == "__main__":
    main()
