// COG (planned, actual), ZMP (reference, model, measured), the support polygon, the footsteps
// of the walk (started: orange, completed: green; the rectangle at the desired sole pose, a dot
// at the landed one), the planned footsteps ahead (the server's plan topic: blue soles, the
// path through them; grey once landed) and the goal of the route being sent.
import * as THREE from 'three';

function sphere(colour, r) {
  const m = new THREE.Mesh(new THREE.SphereGeometry(r, 16, 12), new THREE.MeshBasicMaterial({ color: colour, depthTest: false }));
  m.renderOrder = 10;
  return m;
}

export class Overlays {
  constructor(scene) {
    this.group = new THREE.Group();
    this.group.name = 'overlays';
    scene.add(this.group);
    this.planGroup = new THREE.Group();  // its own group: shown and hidden on its own
    this.planGroup.name = 'plan';
    scene.add(this.planGroup);
    this.planSteps = [];
    this.planMsg = null;
    this.cogPlanned = sphere(0xffff00, 0.008);
    this.cog = sphere(0x00ffff, 0.008);
    this.cogGround = sphere(0x00ffff, 0.005);
    this.zmpRef = sphere(0xff00ff, 0.006);
    this.zmpModel = sphere(0xffaa00, 0.005);
    this.zmp = sphere(0xff4444, 0.006);
    for (const m of [this.cogPlanned, this.cog, this.cogGround, this.zmpRef, this.zmpModel, this.zmp]) this.group.add(m);
    this.support = new THREE.LineLoop(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: 0x44ff44, depthTest: false }));
    this.support.renderOrder = 9;
    this.group.add(this.support);
    this.stepGroup = new THREE.Group();
    this.group.add(this.stepGroup);
    this.goalArrow = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.1, 0xffffff);
    this.goalArrow.visible = false;
    this.group.add(this.goalArrow);
  }
  update(s) {
    this.cogPlanned.position.set(...s.cog_planned);
    this.cog.position.set(...s.cog);
    this.cogGround.position.set(s.cog[0], s.cog[1], s.zmp_ref[2] + 0.002);
    this.zmpRef.position.set(s.zmp_ref[0], s.zmp_ref[1], s.zmp_ref[2] + 0.003);
    this.zmpModel.position.set(s.zmp_model[0], s.zmp_model[1], s.zmp_model[2] + 0.003);
    this.zmp.visible = s.zmp_valid;
    this.zmp.position.set(s.zmp[0], s.zmp[1], s.zmp[2] + 0.003);
    const z = Math.min(s.soles[0].p[2], s.soles[1].p[2]) + 0.002;
    const pts = s.support.map((p) => new THREE.Vector3(p[0], p[1], z));
    this.support.geometry.dispose();
    this.support.geometry = new THREE.BufferGeometry().setFromPoints(pts);
  }
  steps(steps, hello) {
    for (const c of [...this.stepGroup.children]) { this.stepGroup.remove(c); c.geometry && c.geometry.dispose(); }
    if (!hello) return;
    const lo = hello.foot_min, hi = hello.foot_max;
    for (const st of steps) {
      const yLo = st.side === 'left' ? lo[1] : -hi[1], yHi = st.side === 'left' ? hi[1] : -lo[1];
      const corners = [[lo[0], yLo], [hi[0], yLo], [hi[0], yHi], [lo[0], yHi]].map((c) => new THREE.Vector3(c[0], c[1], 0.001));
      const line = new THREE.LineLoop(new THREE.BufferGeometry().setFromPoints(corners),
        new THREE.LineBasicMaterial({ color: st.status === 'completed' ? 0x55dd55 : 0xffaa33 }));
      line.position.set(...st.desired.p);
      line.quaternion.set(...st.desired.q);
      this.stepGroup.add(line);
      if (st.status === 'completed') {
        const dot = sphere(0x55dd55, 0.004);
        dot.position.set(...st.actual.p);
        this.stepGroup.add(dot);
      }
    }
  }
  // The plan message (the footsteps the robot walks now): a filled sole per footstep at its
  // landing pose and a line through the footholds in walking order.
  plan(msg, hello) {
    for (const c of [...this.planGroup.children]) {
      this.planGroup.remove(c);
      c.traverse((o) => { o.geometry && o.geometry.dispose(); o.material && o.material.dispose(); });
    }
    this.planSteps = [];
    this.planMsg = msg;
    if (!hello || !msg || !msg.footsteps.length) return;
    const lo = hello.foot_min, hi = hello.foot_max;
    const path = [];
    for (const f of msg.footsteps) {
      const yLo = f.side === 'left' ? lo[1] : -hi[1], yHi = f.side === 'left' ? hi[1] : -lo[1];
      const w = hi[0] - lo[0], h = yHi - yLo;
      const fill = new THREE.Mesh(new THREE.PlaneGeometry(w, h),
        new THREE.MeshBasicMaterial({ color: f.side === 'left' ? 0x3d8bff : 0x35c4ff, transparent: true, opacity: 0.55, depthTest: false, side: THREE.DoubleSide }));
      fill.position.set((lo[0] + hi[0]) / 2, (yLo + yHi) / 2, 0.0015);
      fill.renderOrder = 8;
      const corners = [[lo[0], yLo], [hi[0], yLo], [hi[0], yHi], [lo[0], yHi]].map((c) => new THREE.Vector3(c[0], c[1], 0.002));
      const edge = new THREE.LineLoop(new THREE.BufferGeometry().setFromPoints(corners),
        new THREE.LineBasicMaterial({ color: 0xd8ecff, depthTest: false }));
      edge.renderOrder = 8;
      const sole = new THREE.Group();
      sole.add(fill, edge);
      sole.position.set(...f.sole.p);
      sole.quaternion.set(...f.sole.q);
      sole.userData = { index: f.index, touch_down: f.touch_down, fill, colour: fill.material.color.getHex() };
      this.planGroup.add(sole);
      this.planSteps.push(sole);
      path.push(new THREE.Vector3(f.sole.p[0], f.sole.p[1], f.sole.p[2] + 0.003));
    }
    if (path.length > 1) {
      const line = new THREE.Line(new THREE.BufferGeometry().setFromPoints(path),
        new THREE.LineDashedMaterial({ color: 0x9fd0ff, dashSize: 0.02, gapSize: 0.015, depthTest: false }));
      line.computeLineDistances();
      line.renderOrder = 8;
      this.planGroup.add(line);
    }
  }
  // At server time t: the footsteps not landed yet are ahead (blue), the landed ones grey.
  planTime(t) {
    let ahead = 0;
    for (const s of this.planSteps) {
      const landed = t >= s.userData.touch_down;
      s.userData.fill.material.color.setHex(landed ? 0xa8b0b8 : s.userData.colour);
      s.userData.fill.material.opacity = landed ? 0.35 : 0.55;
      ahead += !landed;
    }
    return ahead;
  }
  planned() { return { msg: this.planMsg, drawn: this.planSteps.length }; }
  setPlanVisible(on) { this.planGroup.visible = on; }
  goal(start, end) {
    const d = new THREE.Vector3(end.x - start.x, end.y - start.y, 0);
    if (d.length() < 0.03) d.set(1, 0, 0);
    this.goalArrow.position.set(start.x, start.y, 0.01);
    this.goalArrow.setDirection(d.normalize());
    this.goalArrow.visible = true;
  }
  setVisible(on) { this.group.visible = on; this.planGroup.visible = on; }
}
