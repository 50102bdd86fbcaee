#!/usr/bin/env python3
"""A burst against `rotviz serve`: CLIENTS clients at once send REQUESTS small renders in all
(a 20-frame 160x90 APNG of the heavy top, each scene text new so the cache answers none), on
their own connections, without retrying a 503 (a careless client) or honouring Retry-After
(--retry). Prints how many were drawn and refused, the wall time, the renders a second and
the server's peak resident memory.

    python3 benches/serve_burst.py [--binary target/release/rotviz] [--clients 24]
        [--requests 220] [--retry] [-- SERVE FLAGS...]

Standard library only, so that it runs on a fresh machine beside the binary it measures.
"""

import argparse
import http.client
import os
import subprocess
import sys
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--binary", default=os.path.join(ROOT, "target/release/rotviz"))
    parser.add_argument("--clients", type=int, default=24)
    parser.add_argument("--requests", type=int, default=220)
    parser.add_argument("--retry", action="store_true", help="honour Retry-After")
    parser.add_argument("serve_flags", nargs="*")
    args = parser.parse_args()

    server = subprocess.Popen(
        [args.binary, "serve", "--listen", "127.0.0.1:0", *args.serve_flags],
        stderr=subprocess.PIPE,
        text=True,
    )
    port = None
    for line in server.stderr:
        if line.startswith("rotviz: listening on http://"):
            port = int(line.split()[3].rsplit(":", 1)[1])
            break
    if port is None:
        sys.exit("the server did not start")
    # Keep reading its log so that it never blocks on a full pipe.
    threading.Thread(target=lambda: [None for _ in server.stderr], daemon=True).start()

    with open(os.path.join(ROOT, "scenes/heavy-top.toml")) as f:
        top = f.read()
    path = "/v1/render?format=apng&frames=20&size=160x90"
    counter = iter(range(args.requests))
    lock = threading.Lock()
    statuses = []
    retries = [0]

    def client():
        while True:
            with lock:
                n = next(counter, None)
            if n is None:
                return
            body = f"{top}\n# burst {n} {time.time_ns()}\n".encode()
            while True:
                connection = http.client.HTTPConnection("127.0.0.1", port, timeout=300)
                connection.request(
                    "POST", path, body=body, headers={"Content-Type": "application/toml"}
                )
                response = connection.getresponse()
                response.read()
                connection.close()
                if response.status == 503 and args.retry:
                    with lock:
                        retries[0] += 1
                    time.sleep(float(response.getheader("Retry-After", "1")))
                    continue
                with lock:
                    statuses.append(response.status)
                break

    started = time.perf_counter()
    threads = [threading.Thread(target=client) for _ in range(args.clients)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    seconds = time.perf_counter() - started
    peak = "?"
    try:
        with open(f"/proc/{server.pid}/status") as f:
            peak = next(l.split()[1] for l in f if l.startswith("VmHWM")) + " KiB"
    except (OSError, StopIteration):
        pass
    server.terminate()
    server.wait(timeout=60)

    drawn = statuses.count(200)
    refused = statuses.count(503)
    other = len(statuses) - drawn - refused
    print(
        f"{args.clients} clients, {len(statuses)} requests: {drawn} drawn, {refused} refused (503), "
        f"{other} other; {seconds:.2f} s, {drawn / seconds:.1f} renders/s"
        + (f"; {retries[0]} retries after 503" if args.retry else "")
        + f"; server peak RSS {peak}"
    )


if __name__ == "__main__":
    main()
