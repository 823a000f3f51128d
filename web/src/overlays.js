// COG (planned, actual), ZMP (reference, model, measured), the support polygon, the footsteps
// of the walk (started: orange, completed: green; the rectangle at the desired sole pose, a dot
// at the landed one) and the goal of the route being sent.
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
  goal(start, end) {
    const d = new THREE.Vector3(end.x - start.x, end.y - start.y, 0);
    if (d.length() < 0.03) d.set(1, 0, 0);
    this.goalArrow.position.set(start.x, start.y, 0.01);
    this.goalArrow.setDirection(d.normalize());
    this.goalArrow.visible = true;
  }
  setVisible(on) { this.group.visible = on; }
}
