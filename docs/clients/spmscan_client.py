#!/usr/bin/env python3
"""spmscan_client.py: a minimal client of spmscand's JSON-RPC 2.0 API, Python 3 standard library only.

spmscand speaks JSON-RPC 2.0 on a Unix socket, one JSON text per line. This file is both a
command-line tool and a module to copy from:

    python3 spmscan_client.py status.get
    python3 spmscan_client.py --socket /run/spmscand/spmscand.sock scan.frame.set '{"size_x_nm": 500}'
    python3 spmscan_client.py --watch 5            # status.update notifications, one JSON a line
    python3 spmscan_client.py --tcp 127.0.0.1:7766 --token-file ~/.spmscan-token status.get

    from spmscan_client import Client
    with Client("/run/spmscand/spmscand.sock") as c:
        print(c.call("status.get")["state"])

Exit codes: 0 success; 2 an invalid-params error reply (-32602); 1 any other error reply or a
failed connection. Errors print "error CODE: MESSAGE" on stderr.
"""

import argparse
import json
import os
import socket
import sys

INVALID_PARAMS = -32602
AUTH_REQUIRED = -32010  # TCP: a method before a successful auth.login
AUTH_FAILED = -32011  # auth.login with a wrong token


def read_token_file(path):
    """The token in `path` (one line; the trailing newline dropped)."""
    with open(path, "rb") as f:
        token = f.read().decode("ascii").rstrip("\r\n")
    if not token:
        raise ValueError(f"token file {path} is empty")
    return token


def default_socket_path():
    """$SPMSCAN_SOCKET, else spmscand.sock in $RUNTIME_DIRECTORY, else /run/spmscand/."""
    if os.environ.get("SPMSCAN_SOCKET"):
        return os.environ["SPMSCAN_SOCKET"]
    runtime = os.environ.get("RUNTIME_DIRECTORY", "").split(":")[0]
    if runtime:
        return os.path.join(runtime, "spmscand.sock")
    return "/run/spmscand/spmscand.sock"


class RpcError(Exception):
    """The daemon answered with a JSON-RPC error object."""

    def __init__(self, error):
        self.code = error.get("code", 0)
        self.message = error.get("message", json.dumps(error))
        self.data = error.get("data")
        super().__init__(f"error {self.code}: {self.message}")


class Client:
    """One connection: call() matches replies by id; notifications that arrive while waiting
    for a reply are kept and handed out by notifications()."""

    def __init__(self, path=None, timeout=5.0, tcp=None, token=None):
        """Connects to the Unix socket `path`, or with tcp=(host, port) over TCP, where the
        daemon requires `token` (see read_token_file): auth.login is sent first."""
        self.path = path if tcp is None else f"{tcp[0]}:{tcp[1]}"
        self.timeout = timeout
        family = socket.AF_UNIX if tcp is None else socket.AF_INET6 if ":" in tcp[0] else socket.AF_INET
        self._sock = socket.socket(family, socket.SOCK_STREAM)
        self._sock.settimeout(timeout)
        try:
            self._sock.connect(path if tcp is None else tcp)
        except OSError as e:
            self._sock.close()
            raise ConnectionError(
                f"cannot connect to {self.path}: {e.strerror or e} (is spmscand running?)"
            ) from None
        self._file = self._sock.makefile("rb")
        self._next_id = 1
        self._pending = []
        if tcp is not None:
            if token is None:
                self.close()
                raise ValueError("a TCP connection needs a token (--token-file)")
            self.call("auth.login", {"token": token})

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        """Closes the connection (which also ends a subscription)."""
        self._file.close()
        self._sock.close()

    def _read(self):
        line = self._file.readline()
        if not line:
            raise ConnectionError(f"spmscand closed the connection on {self.path}")
        return json.loads(line)

    def call(self, method, params=None):
        """Sends one request and returns its result; raises RpcError for an error reply."""
        request_id = self._next_id
        self._next_id += 1
        request = {"jsonrpc": "2.0", "id": request_id, "method": method}
        if params is not None:
            request["params"] = params
        self._sock.settimeout(self.timeout)
        self._sock.sendall((json.dumps(request) + "\n").encode())
        while True:
            try:
                message = self._read()
            except socket.timeout:
                raise TimeoutError(
                    f"no reply to {method} from spmscand on {self.path} within {self.timeout} s"
                ) from None
            if "id" not in message:
                self._pending.append(message)  # a notification, e.g. status.update
                continue
            if message["id"] not in (request_id, None):
                continue  # the late reply to an earlier request
            if "error" in message:
                raise RpcError(message["error"])
            return message.get("result")

    def notifications(self):
        """Yields notifications (whole messages) as they arrive, without a timeout."""
        self._sock.settimeout(None)
        while True:
            while self._pending:
                yield self._pending.pop(0)
            message = self._read()
            if "id" not in message:
                yield message

    def subscribe(self, rate_hz):
        """Subscribes to status; yields the params of each status.update (only the fields
        that changed, the first holding all)."""
        self.call("status.subscribe", {"rate_hz": rate_hz})
        for n in self.notifications():
            if n.get("method") == "status.update":
                yield n.get("params", {})


def main():
    parser = argparse.ArgumentParser(description="Call a method of spmscand's JSON-RPC API.")
    parser.add_argument("--socket", default=default_socket_path(), help="spmscand's socket")
    parser.add_argument("--tcp", metavar="HOST:PORT", default=os.environ.get("SPMSCAN_TCP"),
                        help="connect over TCP instead of the socket (needs --token-file)")
    parser.add_argument("--token-file", default=os.environ.get("SPMSCAN_TOKEN_FILE"),
                        help="the file holding the daemon's TCP token (api.tcp.token_file)")
    parser.add_argument("--timeout", type=float, default=5.0, help="reply timeout, s")
    parser.add_argument("--watch", type=float, metavar="RATE_HZ",
                        help="subscribe to status and print each update (Ctrl-C ends)")
    parser.add_argument("--count", type=int, default=0,
                        help="with --watch: stop after this many updates (0: never)")
    parser.add_argument("method", nargs="?", help="the method, e.g. status.get")
    parser.add_argument("params", nargs="?", help="its params as JSON, e.g. '{\"rate_hz\": 5}'")
    args = parser.parse_args()
    if args.watch is None and args.method is None:
        parser.error("give a METHOD or --watch RATE_HZ")
    try:
        params = json.loads(args.params) if args.params is not None else None
    except json.JSONDecodeError as e:
        parser.error(f"invalid params JSON: {e}")

    tcp = None
    if args.tcp is not None:
        host, _, port = args.tcp.rpartition(":")
        if not host or not port.isdigit():
            parser.error(f"--tcp {args.tcp}: expected HOST:PORT")
        if args.token_file is None:
            parser.error("--tcp needs --token-file")
        tcp = (host.strip("[]"), int(port))

    try:
        token = read_token_file(args.token_file) if tcp is not None else None
        with Client(args.socket, args.timeout, tcp=tcp, token=token) as client:
            if args.watch is None:
                print(json.dumps(client.call(args.method, params), indent=2, sort_keys=True))
                return 0
            for shown, update in enumerate(client.subscribe(args.watch), start=1):
                print(json.dumps(update, sort_keys=True), flush=True)
                if shown == args.count:
                    break
            return 0
    except RpcError as e:
        print(e, file=sys.stderr)
        return 2 if e.code == INVALID_PARAMS else 1
    except (OSError, ValueError) as e:  # ConnectionError, a timeout, a garbled reply
        print(f"spmscan_client: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
