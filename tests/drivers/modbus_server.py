#!/usr/bin/python3
# modbus_server.py: a Modbus TCP or RTU server for the Modbus driver's tests — pymodbus' own
# server and datastore (Debian python3-pymodbus 3.0), with a log of every register write and a
# dump of the datastore on SIGUSR1, so that a test reads what the driver wrote independently.
#
#   modbus_server.py --tcp PORT | --rtu DEVICE [--baud 115200] [--parity N] [--slave 1]
#                    [--registers 256] [--preset ADDRESS VALUE]… [--input ADDRESS VALUE]…
#                    [--dump FILE] [--ready FILE]
#
# Holding and input registers 0 … registers−1 (zero-based addresses: zero_mode); a request
# beyond them gets pymodbus' "illegal data address" exception (code 2). On SIGUSR1 the server
# writes {"holding": [...], "input": [...], "writes": [[address, [words…]], …]} to FILE (via a
# temporary file and rename, so that the reader never sees half of it). --ready FILE is created
# once the server listens. SIGTERM stops it.
import argparse
import asyncio
import json
import os
import signal
import sys

from pymodbus.datastore import (ModbusSequentialDataBlock, ModbusServerContext,
                                ModbusSlaveContext)
from pymodbus.server import StartAsyncSerialServer, StartAsyncTcpServer
from pymodbus.transaction import ModbusRtuFramer


class LoggedBlock(ModbusSequentialDataBlock):
    """A sequential block that remembers every write (address, words) in order."""

    def __init__(self, address, values):
        super().__init__(address, values)
        self.writes = []

    def setValues(self, address, values):  # pylint: disable=invalid-name
        if not isinstance(values, list):
            values = [values]
        self.writes.append([address, list(values)])
        super().setValues(address, values)


def dump(path, holding, inputs):
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump({"holding": holding.values, "input": inputs.values, "writes": holding.writes}, f)
    os.rename(tmp, path)


async def main():
    p = argparse.ArgumentParser()
    p.add_argument("--tcp", type=int)
    p.add_argument("--rtu")
    p.add_argument("--baud", type=int, default=115200)
    p.add_argument("--parity", default="N")
    p.add_argument("--slave", type=int, default=1)
    p.add_argument("--registers", type=int, default=256)
    p.add_argument("--preset", type=int, nargs=2, action="append", default=[],
                   metavar=("ADDRESS", "VALUE"), help="a holding register's initial value")
    p.add_argument("--input", type=int, nargs=2, action="append", default=[],
                   metavar=("ADDRESS", "VALUE"), help="an input register's value")
    p.add_argument("--dump")
    p.add_argument("--ready")
    a = p.parse_args()
    holding = LoggedBlock(0, [0] * a.registers)
    inputs = ModbusSequentialDataBlock(0, [0] * a.registers)
    for address, value in a.preset:
        holding.values[address] = value  # not a write: not logged
    for address, value in a.input:
        inputs.setValues(address, [value])
    slave = ModbusSlaveContext(hr=holding, ir=inputs, zero_mode=True)
    context = ModbusServerContext(slaves={a.slave: slave}, single=False)
    loop = asyncio.get_running_loop()
    if a.dump:
        loop.add_signal_handler(signal.SIGUSR1, dump, a.dump, holding, inputs)
    stop = asyncio.Event()
    loop.add_signal_handler(signal.SIGTERM, stop.set)
    if a.tcp is not None:
        server = await StartAsyncTcpServer(context=context, address=("127.0.0.1", a.tcp),
                                           allow_reuse_address=True, defer_start=True)
    else:
        server = await StartAsyncSerialServer(context=context, framer=ModbusRtuFramer,
                                              port=a.rtu, baudrate=a.baud, parity=a.parity,
                                              bytesize=8, stopbits=1, timeout=0.005,
                                              defer_start=True)
        await server.start()
    task = asyncio.create_task(server.serve_forever())
    await asyncio.sleep(0.2 if a.rtu else 0.05)
    if a.ready:
        with open(a.ready, "w", encoding="utf-8") as f:
            f.write("ready\n")
    await stop.wait()
    await server.shutdown()
    task.cancel()


if __name__ == "__main__":
    try:
        asyncio.run(main())
    except KeyboardInterrupt:
        sys.exit(0)
