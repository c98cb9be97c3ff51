// Load measurement of the live stream: N clients (default 20) read /api/live/stream of a
// fresh `sslrl serve` for D seconds (default 10) and the frame rate each one received is
// printed, with the simulator's own rate. docs/viewer.md quotes the result.
//
// usage: node load_clients.mjs SSLRL_BINARY [CLIENTS] [SECONDS] [SPEED: 1|4|max]
import { spawn } from 'node:child_process';

const [sslrl, clientsArg = '20', secondsArg = '10', speed = '1'] = process.argv.slice(2);
if (!sslrl) {
  console.error('usage: node load_clients.mjs SSLRL_BINARY [CLIENTS] [SECONDS]');
  process.exit(2);
}
const clients = Number(clientsArg), seconds = Number(secondsArg);
const server = spawn(sslrl, ['serve', '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
process.on('exit', () => server.kill('SIGKILL'));
const url = await new Promise((resolve, reject) => {
  let out = '';
  setTimeout(() => reject(new Error('no URL in 10 s')), 10_000);
  server.stdout.on('data', (c) => { out += c; const m = out.match(/http:\/\/[^\s]+\//); if (m) resolve(m[0]); });
});

const counts = new Array(clients).fill(0);  // frames received, per client

async function reader(i, stop) {
  const res = await fetch(url + 'api/live/stream', { signal: stop.signal });
  const r = res.body.getReader();
  const dec = new TextDecoder();
  let buf = '', frames = 0, first = null, last = null;
  try {
    for (;;) {
      const { value, done } = await r.read();
      if (done) break;
      buf += dec.decode(value, { stream: true });
      let k;
      while ((k = buf.indexOf('\n\n')) >= 0) {
        const ev = buf.slice(0, k);
        buf = buf.slice(k + 2);
        if (!ev.startsWith('data: ')) continue;
        const s = JSON.parse(ev.slice(6)).s;
        frames++;
        counts[i]++;
        if (first === null) first = s;
        last = s;
      }
    }
  } catch (e) { if (e.name !== 'AbortError') throw e; }
  return { i, frames };
}

await fetch(url + 'api/live/control', { method: 'POST', headers: { 'Content-Type': 'application/json' },
  body: JSON.stringify({ speed: speed === 'max' ? 'max' : Number(speed) }) });
const status = async () => (await fetch(url + 'api/live/status')).json();
const stop = new AbortController();
const readers = Array.from({ length: clients }, (_, i) => reader(i, stop));
await new Promise((r) => setTimeout(r, 1000));  // every client connected
const s0 = await status(), t0 = performance.now(), c0 = [...counts];
await new Promise((r) => setTimeout(r, seconds * 1000));
const s1 = await status(), t1 = performance.now(), c1 = [...counts];
stop.abort();
const results = await Promise.all(readers);
const wall = (t1 - t0) / 1000;
const rates = c1.map((n, i) => (n - c0[i]) / wall);
if (results.some((r) => r.frames === 0)) console.log('a client received nothing');
const min = Math.min(...rates), max = Math.max(...rates), mean = rates.reduce((a, b) => a + b, 0) / rates.length;
console.log(`clients ${clients}, speed ${speed}, ${seconds} s measured`);
console.log(`simulator published ${((s1.frames_published - s0.frames_published) / wall).toFixed(1)} frames/s, simulated ${((s1.frames_simulated - s0.frames_simulated) / wall).toFixed(1)} control steps/s, live clients ${s1.clients}, frames dropped ${s1.frames_dropped}`);
console.log(`per client received frames/s: min ${min.toFixed(1)}, mean ${mean.toFixed(1)}, max ${max.toFixed(1)}`);
server.kill('SIGTERM');
process.exit(0);
