#!/usr/bin/env python3
"""An independent Modbus TCP client (python3-pymodbus, not Qt) for the robot-sim encoder tests.

Reads the encoder registers --reads times, every --period-ms, and brackets each read with the
simulator's SimTime() on its dashboard port (plain socket), printing one JSON line per read:
{"t0": sim time before, "t1": sim time after, "regs": [register values]}.
"""
import argparse
import json
import socket
import time

from pymodbus.client import ModbusTcpClient


def sim_time(sock):
    sock.sendall(b"SimTime()")
    buf = b""
    while not buf.endswith(b";"):
        chunk = sock.recv(4096)
        if not chunk:
            raise RuntimeError("dashboard closed")
        buf += chunk
    # "0,{12.345},SimTime();"
    text = buf.decode()
    return float(text[text.index("{") + 1:text.index("}")])


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--port", type=int, required=True)
    p.add_argument("--dashboard-port", type=int, required=True)
    p.add_argument("--address", type=int, default=0)
    p.add_argument("--count", type=int, default=2)
    p.add_argument("--table", choices=("holding", "input"), default="holding")
    p.add_argument("--unit", type=int, default=1)
    p.add_argument("--reads", type=int, default=20)
    p.add_argument("--period-ms", type=float, default=20.0)
    a = p.parse_args()

    dash = socket.create_connection(("127.0.0.1", a.dashboard_port), timeout=5)
    client = ModbusTcpClient("127.0.0.1", port=a.port, timeout=3)
    if not client.connect():
        print(json.dumps({"error": "connect failed"}), flush=True)
        return
    for _ in range(a.reads):
        t0 = sim_time(dash)
        if a.table == "holding":
            r = client.read_holding_registers(a.address, a.count, slave=a.unit)
        else:
            r = client.read_input_registers(a.address, a.count, slave=a.unit)
        t1 = sim_time(dash)
        if r.isError():
            print(json.dumps({"error": str(r)}), flush=True)
        else:
            print(json.dumps({"t0": t0, "t1": t1, "regs": list(r.registers)}), flush=True)
        time.sleep(a.period_ms / 1000.0)
    client.close()


if __name__ == "__main__":
    main()
