// Live charts (uPlot): the ZMP error |measured - reference| and |model - reference| with the COG
// tracking error |actual - planned| (xy, mm); the joint tracking of the joint chosen: its
// commanded angle (the target sent to the motors, state q_cmd) and measured angle (q), and the
// tracking error command - measured of that joint and the largest |error| over all joints (mrad).
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';

const N = 600;  // 10 s at 60 Hz

function plot(el, series, height) {
  const data = [[], ...series.map(() => [])];
  const u = new uPlot({
    width: 340, height,
    legend: { show: true },
    scales: { x: { time: false } },
    axes: [{ stroke: '#aab', grid: { stroke: '#333a' } }, { stroke: '#aab', grid: { stroke: '#333a' } }],
    series: [{ label: 't [s]' }, ...series],
  }, data, el);
  return { u, data };
}

export function makeCharts(zmpEl, jointEl, trackEl) {
  const zmp = plot(zmpEl, [
    { label: 'ZMP meas', stroke: '#f44' }, { label: 'ZMP model', stroke: '#fa0' }, { label: 'COG', stroke: '#0ff' }], 150);
  const joint = plot(jointEl, [{ label: 'q cmd [rad]', stroke: '#ff8' }, { label: 'q meas [rad]', stroke: '#8f8' }], 130);
  const track = plot(trackEl, [{ label: 'cmd - meas [mrad]', stroke: '#f8f' }, { label: 'max |err| all [mrad]', stroke: '#f84' }], 120);
  const sel = document.getElementById('joint');
  let last = 0, samples = 0;
  const hyp = (a, b) => 1e3 * Math.hypot(a[0] - b[0], a[1] - b[1]);
  const add = (c, vals) => {
    for (let i = 0; i < vals.length; ++i) c.data[i].push(vals[i]);
    if (c.data[0].length > N) for (const a of c.data) a.shift();
  };
  function clear() {
    for (const c of [zmp, joint, track]) { for (const a of c.data) a.length = 0; c.u.setData(c.data); }
  }
  function push(s) {
    const n = zmp.data[0].length;
    if (n && s.t < zmp.data[0][n - 1] - 0.5) clear();  // a reset or load: the server's time starts again
    add(zmp, [s.t, s.zmp_valid ? hyp(s.zmp, s.zmp_ref) : null, hyp(s.zmp_model, s.zmp_ref), hyp(s.cog, s.cog_planned)]);
    const j = Number(sel.value || 0);
    const cmd = s.q_cmd && s.q_cmd.length === s.q.length ? s.q_cmd : null;
    let worst = null;
    if (cmd) { worst = 0; for (let i = 0; i < cmd.length; ++i) worst = Math.max(worst, Math.abs(cmd[i] - s.q[i])); }
    add(joint, [s.t, cmd ? cmd[j] : null, s.q[j] ?? null]);
    add(track, [s.t, cmd ? 1e3 * (cmd[j] - s.q[j]) : null, worst === null ? null : 1e3 * worst]);
    samples++;
    const now = performance.now();
    if (now - last > 100) {  // redraw at 10 Hz
      last = now;
      zmp.u.setData(zmp.data);
      joint.u.setData(joint.data);
      track.u.setData(track.data);
    }
  }
  // What the end-to-end test reads: the samples charted and the newest tracking values.
  function read() {
    const n = track.data[0].length;
    return { samples, points: n, cmd: joint.data[1][n - 1], meas: joint.data[2][n - 1], err_mrad: track.data[1][n - 1], max_err_mrad: track.data[2][n - 1] };
  }
  return { push, clear, read };
}
