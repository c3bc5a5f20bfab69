// Keyboard-accessible tabs (WAI-ARIA pattern): click or arrow keys switch the visible panel.
export function wireTabs(tablist) {
  const tabs = Array.from(tablist.querySelectorAll('[role=tab]'));
  const select = (tab, focus = false) => {
    for (const t of tabs) {
      const selected = t === tab;
      t.setAttribute('aria-selected', String(selected));
      t.tabIndex = selected ? 0 : -1;
      document.getElementById(t.getAttribute('aria-controls')).hidden = !selected;
    }
    if (focus) tab.focus();
  };
  for (const tab of tabs) tab.addEventListener('click', () => select(tab));
  tablist.addEventListener('keydown', (event) => {
    const i = tabs.indexOf(document.activeElement);
    if (i < 0) return;
    if (event.key === 'ArrowRight') select(tabs[(i + 1) % tabs.length], true);
    else if (event.key === 'ArrowLeft') select(tabs[(i + tabs.length - 1) % tabs.length], true);
    else return;
    event.preventDefault();
  });
  return { select: (id) => select(tabs.find((t) => t.id === id)) };
}
