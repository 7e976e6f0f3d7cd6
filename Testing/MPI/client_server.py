"""Client-server: mpiexec -n 2 pvserver on 127.0.0.1, pvpython connects and deforms.

Usage: python3 client_server.py MPIEXEC PVSERVER PVPYTHON PLUGIN_PATH

Starts `mpiexec -n 2 pvserver` on a free port (another one if it is taken), waits until it
accepts connections, runs client_server_client.py in pvpython against it, and shuts the
server down: it exits by itself when its only client disconnects, and its whole process
group is killed on any timeout. Every wait is bounded. Exit code 0 when the client passed.
"""
import os
import signal
import socket
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
READY_SECONDS, CLIENT_SECONDS, EXIT_SECONDS = 60, 240, 30


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def kill(server):
    if server.poll() is None:
        os.killpg(server.pid, signal.SIGTERM)
        try:
            server.wait(5)
        except subprocess.TimeoutExpired:
            os.killpg(server.pid, signal.SIGKILL)
            server.wait(5)


def start_server(mpiexec, pvserver, env, attempts=3):
    """The server process and its port once it listens; pvserver exits at once (rc 0) when
    its port is taken, so a few ports are tried."""
    for attempt in range(attempts):
        port = free_port()
        server = subprocess.Popen(
            [mpiexec, "--oversubscribe", "-n", "2", pvserver, "--server-port=%d" % port,
             "--hostname=127.0.0.1", "--force-offscreen-rendering", "--disable-registry"],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env,
            start_new_session=True)  # its own process group: killpg ends mpiexec and ranks
        ready = threading.Event()

        def read(process=server, event=ready):
            for line in process.stdout:
                print("[server] " + line.rstrip(), flush=True)
                if "Accepting connection" in line:
                    event.set()

        threading.Thread(target=read, daemon=True).start()
        deadline = time.time() + READY_SECONDS
        while time.time() < deadline and not ready.is_set() and server.poll() is None:
            ready.wait(0.2)
        if ready.is_set():
            return server, port
        print("[driver] attempt %d: the server did not start (rc %s)" % (attempt, server.poll()),
              flush=True)
        kill(server)
    return None, None


def main():
    mpiexec, pvserver, pvpython, plugin = sys.argv[1:5]
    started = time.time()
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    env.pop("DISPLAY", None)  # data only: no X server needed
    server, port = start_server(mpiexec, pvserver, env)
    if server is None:
        print("FAILED: pvserver did not start")
        return 1
    print("[driver] server listening on 127.0.0.1:%d after %.1f s" % (port, time.time() - started),
          flush=True)
    try:
        client = subprocess.run(
            [pvpython, "--force-offscreen-rendering", os.path.join(HERE, "client_server_client.py"),
             str(port), plugin], env=env, timeout=CLIENT_SECONDS)
        try:
            server.wait(EXIT_SECONDS)
            print("[driver] the server exited after the client disconnected (%.1f s in all)"
                  % (time.time() - started), flush=True)
        except subprocess.TimeoutExpired:
            print("[driver] the server was still running %d s after the client: killed" % EXIT_SECONDS)
        return client.returncode
    except subprocess.TimeoutExpired:
        print("FAILED: the client did not finish within %d s" % CLIENT_SECONDS)
        return 1
    finally:
        kill(server)


if __name__ == "__main__":
    sys.exit(main())
