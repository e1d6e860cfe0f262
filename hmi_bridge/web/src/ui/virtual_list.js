// A virtualised list: only the rows in view (plus a few) exist in the DOM, so
// 100 robots or 500 alerts cost as much as a screenful. Rows have a fixed height.

import { h } from "./dom.js";
import { visibleRange } from "../core/models.js";

export class VirtualList {
  /**
   * @param {HTMLElement} container scrollable element
   * @param {object} o
   * @param {number} o.rowHeight px
   * @param {() => HTMLElement} o.create a new row element
   * @param {(el: HTMLElement, item: any, index: number) => void} o.update fills a row
   * @param {string} [o.empty] text when there are no items
   */
  constructor(container, { rowHeight, create, update, empty = "" }) {
    this.container = container;
    this.rowHeight = rowHeight;
    this.create = create;
    this.update = update;
    this.items = [];
    this.pool = [];
    this.spacer = h("div", { class: "spacer-rows" });
    this.emptyEl = h("div", { class: "empty" }, empty);
    container.append(this.spacer, this.emptyEl);
    this.dirty = true;
    container.addEventListener("scroll", () => (this.dirty = true), { passive: true });
    new ResizeObserver(() => (this.dirty = true)).observe(container);
  }

  setItems(items) {
    this.items = items;
    this.dirty = true;
  }

  /** Number of row elements in the DOM (tests check the list stays virtual). */
  domRows() {
    return this.pool.filter((el) => !el.hidden).length;
  }

  /** Scrolls so row `index` is visible. */
  reveal(index) {
    const top = index * this.rowHeight;
    const c = this.container;
    if (top < c.scrollTop) c.scrollTop = top;
    else if (top + this.rowHeight > c.scrollTop + c.clientHeight) c.scrollTop = top + this.rowHeight - c.clientHeight;
    this.dirty = true;
  }

  render(force = false) {
    if (!this.dirty && !force) return;
    this.dirty = false;
    const n = this.items.length;
    this.spacer.style.height = `${n * this.rowHeight}px`;
    this.emptyEl.hidden = n > 0;
    const [first, last] = visibleRange(this.container.scrollTop, this.container.clientHeight || 400, this.rowHeight, n);
    const need = last - first;
    while (this.pool.length < need) {
      const el = this.create();
      el.style.top = "0";
      this.container.append(el);
      this.pool.push(el);
    }
    for (let k = 0; k < this.pool.length; k++) {
      const el = this.pool[k];
      if (k >= need) {
        if (!el.hidden) el.hidden = true;
        continue;
      }
      const i = first + k;
      if (el.hidden) el.hidden = false;
      const y = `translateY(${i * this.rowHeight}px)`;
      if (el.style.transform !== y) el.style.transform = y;
      el.dataset.index = String(i);
      this.update(el, this.items[i], i);
    }
  }
}
