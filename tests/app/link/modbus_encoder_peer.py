#!/usr/bin/env python3
"""An independent Modbus TCP peer for the encoder-link tests (python3-pymodbus, not Qt).

Serves a conveyor encoder count in holding (and input) registers: the count starts at --start
and grows by --step every --period-ms, wrapping at 2**bits, stored per --word-order. Prints one
JSON line {"port": N} on stdout once it listens on 127.0.0.1 (ephemeral port), and exits when
its stdin closes (the test ends it by closing the pipe).
"""
import argparse
import asyncio
import json
import sys

from pymodbus.datastore import ModbusSequentialDataBlock, ModbusServerContext, ModbusSlaveContext
from pymodbus.server import StartAsyncTcpServer


def registers(count, bits, order):
    if bits == 16:
        return [count & 0xFFFF, 0]
    hi, lo = (count >> 16) & 0xFFFF, count & 0xFFFF
    return [hi, lo] if order == "high" else [lo, hi]


async def main():
    p = argparse.ArgumentParser()
    p.add_argument("--start", type=int, default=0)
    p.add_argument("--step", type=int, default=100)
    p.add_argument("--period-ms", type=float, default=10.0)
    p.add_argument("--bits", type=int, choices=(16, 32), default=32)
    p.add_argument("--word-order", choices=("high", "low"), default="high")
    p.add_argument("--address", type=int, default=0)
    a = p.parse_args()

    block = ModbusSequentialDataBlock(0, [0] * (a.address + 4))
    slave = ModbusSlaveContext(hr=block, ir=block, zero_mode=True)
    context = ModbusServerContext(slaves=slave, single=True)
    server = await StartAsyncTcpServer(context, address=("127.0.0.1", 0), defer_start=True)
    serving = asyncio.ensure_future(server.serve_forever())
    await server.serving
    port = server.server.sockets[0].getsockname()[1]
    modulus = 1 << a.bits
    count = a.start % modulus
    slave.setValues(3, a.address, registers(count, a.bits, a.word_order))
    print(json.dumps({"port": port}), flush=True)

    loop = asyncio.get_running_loop()
    stdin_closed = loop.run_in_executor(None, sys.stdin.read)
    while not stdin_closed.done():
        await asyncio.sleep(a.period_ms / 1000.0)
        count = (count + a.step) % modulus
        slave.setValues(3, a.address, registers(count, a.bits, a.word_order))
    serving.cancel()


if __name__ == "__main__":
    asyncio.run(main())
