// The server's terrain objects (boxes, slopes, overhead bars) as meshes: each object's footprint
// (centre, half size, yaw) from its bottom up to its top, the top tilted by its slope.
import * as THREE from 'three';

const colours = { box: 0xb08a5a, slope: 0x8aa05a, overhead: 0x6080c0 };

export class TerrainView {
  constructor(scene) {
    this.group = new THREE.Group();
    this.group.name = 'terrain';
    scene.add(this.group);
    this.byId = new Map();
  }
  update(msg) {
    for (const m of this.byId.values()) { this.group.remove(m); m.geometry.dispose(); }
    this.byId.clear();
    this.list = msg.objects;
    for (const o of msg.objects) {
      const g = new THREE.BoxGeometry(2 * o.half[0], 2 * o.half[1], 1);
      const pos = g.attributes.position;
      for (let i = 0; i < pos.count; ++i) {
        const x = pos.getX(i);
        pos.setZ(i, pos.getZ(i) < 0 ? o.bottom : o.top + o.slope * x);
      }
      g.computeVertexNormals();
      const mat = new THREE.MeshStandardMaterial({ color: colours[o.kind] || 0xaaaaaa, transparent: o.kind === 'overhead', opacity: o.kind === 'overhead' ? 0.6 : 1 });
      const mesh = new THREE.Mesh(g, mat);
      mesh.position.set(o.center[0], o.center[1], 0);
      mesh.rotation.z = o.yaw;
      mesh.userData = { id: o.id, base: [o.center[0], o.center[1]] };
      const edges = new THREE.LineSegments(new THREE.EdgesGeometry(g), new THREE.LineBasicMaterial({ color: 0x222222 }));
      mesh.add(edges);
      this.group.add(mesh);
      this.byId.set(o.id, mesh);
    }
  }
  meshes() { return [...this.byId.values()]; }
  objects() { return this.list || []; }
  object(id) { return (this.list || []).find((o) => o.id === id); }
  // While a block is dragged: shown moved by (dx, dy); (0, 0) puts it back.
  preview(id, dx, dy) {
    const m = this.byId.get(id);
    if (m) m.position.set(m.userData.base[0] + dx, m.userData.base[1] + dy, 0);
  }
  setVisible(on) { this.group.visible = on; }
}
