// Control points by mouse click (paper §3, "through mouse clicks"): a click — not a drag, which
// turns the view — becomes a ray from the camera through the pixel; the cad service picks it
// (p1 = entry into the bounding box grown by the clearance, p2 = first hit) and builds the tool frames of the whole ordered path.
import { api } from './api.js';

const CLICK_PX = 5;  // a press that moves further is an orbit/pan, not a pick

export function onSurfaceClick(canvas, handler) {
  let down = null;
  canvas.addEventListener('pointerdown', (e) => { if (e.button === 0) down = { x: e.clientX, y: e.clientY }; });
  canvas.addEventListener('pointerup', (e) => {
    if (!down || e.button !== 0) return;
    const moved = Math.hypot(e.clientX - down.x, e.clientY - down.y);
    down = null;
    if (moved <= CLICK_PX) handler(e.clientX, e.clientY);
  });
}

const fmt = (p) => p.map((v) => v.toFixed(1)).join(', ');

// The ordered pick rays and the path the cad service made of them.
export class WeldPath {
  constructor(listElement, onChange) {
    this.list = listElement;
    this.onChange = onChange;  // (controlPoints) after every successful change
    this.meshId = null;
    this.rays = [];
    this.points = [];
  }

  reset(meshId) {
    this.meshId = meshId;
    this.rays = [];
    this.points = [];
    this.render();
    this.onChange(this.points);
  }

  // Picks one ray; adds it when it hits. Returns the hit, or null for a miss.
  async add(ray) {
    const { hits } = await api.pick(this.meshId, [ray]);
    if (!hits[0]?.hit) return null;
    await this.update([...this.rays, ray]);
    return hits[0];
  }

  async remove(i) { await this.update(this.rays.filter((_, k) => k !== i)); }

  async move(i, delta) {
    const j = i + delta;
    if (j < 0 || j >= this.rays.length) return;
    const rays = [...this.rays];
    [rays[i], rays[j]] = [rays[j], rays[i]];
    await this.update(rays);  // q and so every frame depends on the order
  }

  async update(rays) {
    const points = rays.length ? (await api.path(this.meshId, rays)).control_points : [];
    this.rays = rays;
    this.points = points;
    this.render();
    this.onChange(points);
  }

  render() {
    this.list.replaceChildren(...this.points.map((cp, i) => {
      const li = document.createElement('li');
      const label = document.createElement('span');
      label.textContent = `p2 ${fmt(cp.p2)}`;
      label.title = `p1 ${fmt(cp.p1)}; θ ${cp.weld.angles_deg.theta.toFixed(1)}°, φ ${cp.weld.angles_deg.phi.toFixed(1)}°, β ${cp.weld.angles_deg.beta.toFixed(1)}°`;
      const button = (text, title, action) => {
        const b = document.createElement('button');
        b.textContent = text;
        b.title = title;
        b.addEventListener('click', action);
        return b;
      };
      li.append(label,
        button('↑', 'move up', () => this.guard(this.move(i, -1))),
        button('↓', 'move down', () => this.guard(this.move(i, +1))),
        button('✕', 'remove', () => this.guard(this.remove(i))));
      return li;
    }));
  }

  guard(promise) { promise.catch((e) => this.onError?.(e)); }
}
