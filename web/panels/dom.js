// Panels receive their root element and find their parts inside it (never by a page-wide id),
// so one panel can be mounted, tested or replaced without the rest of the page.

/** The element with id `id` inside `root`; throws naming it when there is none (a typo fails at once). */
export function part(root, id) {
  const element = root.querySelector(`#${id}`);
  if (!element) throw new Error(`no #${id} inside ${root.id ? `#${root.id}` : root.tagName.toLowerCase()}`);
  return element;
}

/** part() bound to one or more roots, searched in order. */
export function parts(...roots) {
  return (id) => {
    for (const root of roots) {
      const element = root.querySelector(`#${id}`);
      if (element) return element;
    }
    return part(roots[0], id);
  };
}
