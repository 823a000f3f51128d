// Live charts (uPlot): the ZMP error |measured - reference| and |model - reference| with the COG
// tracking error |actual - planned| (xy, mm); and one joint's angle and velocity (the state
// carries the measured joints, not the command: q and q_dot of the joint chosen).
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

export function makeCharts(zmpEl, jointEl) {
  const zmp = plot(zmpEl, [
    { label: 'ZMP meas', stroke: '#f44' }, { label: 'ZMP model', stroke: '#fa0' }, { label: 'COG', stroke: '#0ff' }], 150);
  const joint = plot(jointEl, [{ label: 'q [rad]', stroke: '#8f8' }, { label: 'q_dot/10 [rad/s]', stroke: '#88f' }], 130);
  const sel = document.getElementById('joint');
  let last = 0;
  const hyp = (a, b) => 1e3 * Math.hypot(a[0] - b[0], a[1] - b[1]);
  function push(s) {
    const add = (c, vals) => {
      for (let i = 0; i < vals.length; ++i) c.data[i].push(vals[i]);
      if (c.data[0].length > N) for (const a of c.data) a.shift();
    };
    add(zmp, [s.t, s.zmp_valid ? hyp(s.zmp, s.zmp_ref) : null, hyp(s.zmp_model, s.zmp_ref), hyp(s.cog, s.cog_planned)]);
    const j = Number(sel.value || 0);
    add(joint, [s.t, s.q[j] ?? null, s.q_dot[j] !== undefined ? s.q_dot[j] / 10 : null]);
    const now = performance.now();
    if (now - last > 100) {  // redraw at 10 Hz
      last = now;
      zmp.u.setData(zmp.data);
      joint.u.setData(joint.data);
    }
  }
  return { push };
}
