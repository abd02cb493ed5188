"""Fog servers as real processes on 127.0.0.1, and a byte-level man-in-the-middle proxy."""

import os
import socket
import threading

import pytest

from branchguard.protocol.connection import HEADER, HEADER_BYTES


class Proxy:
    """Forwards edge<->fog, letting ``edit_up(index, message) -> list[bytes]`` rewrite each
    whole edge->fog message (index counts messages from 0 = HELLO)."""

    def __init__(self, upstream_port: int, edit_up=None):
        self.listener = socket.create_server(("127.0.0.1", 0))
        self.port = self.listener.getsockname()[1]
        self.upstream_port, self.edit_up = upstream_port, edit_up
        threading.Thread(target=self._serve, daemon=True).start()

    def _serve(self):
        edge, _ = self.listener.accept()
        fog = socket.create_connection(("127.0.0.1", self.upstream_port))
        threading.Thread(target=self._pipe, args=(fog, edge), daemon=True).start()
        buf, index = b"", 0
        try:
            while data := edge.recv(1 << 16):
                buf += data
                while len(buf) >= HEADER_BYTES:
                    length = HEADER.unpack_from(buf)[-1]
                    if len(buf) < HEADER_BYTES + length:
                        break
                    msg, buf = buf[:HEADER_BYTES + length], buf[HEADER_BYTES + length:]
                    for out in (self.edit_up(index, msg) if self.edit_up else [msg]):
                        fog.sendall(out)
                    index += 1
        except OSError:
            pass
        finally:
            fog.close()
            edge.close()

    @staticmethod
    def _pipe(src, dst):
        try:
            while data := src.recv(1 << 16):
                dst.sendall(data)
        except OSError:
            pass
        finally:
            dst.close()


@pytest.fixture
def key_files(tmp_path):
    from branchguard.protocol.crypto import write_key

    a, b = tmp_path / "a.key", tmp_path / "b.key"
    write_key(str(a))
    write_key(str(b))
    return a, b


os.environ.setdefault("PYTHONUNBUFFERED", "1")
