// Keyboard-accessible tabs (WAI-ARIA pattern): click, arrow keys, Home or End switch the visible panel
// (one Tab stop for the tab list: the selected tab).
// onSelect(tabId) after each switch (the session keeps the open tab).
export function wireTabs(tablist, { onSelect = () => {} } = {}) {
  const tabs = Array.from(tablist.querySelectorAll('[role=tab]'));
  // The panels share one scrolling column: each tab keeps its own scroll position, so a tab opened
  // for the first time starts at its title rather than wherever the previous one was scrolled to.
  const scroller = tablist.closest('.sidebar');
  const scrollOf = new Map();
  let current = tabs.find((t) => t.getAttribute('aria-selected') === 'true');
  const select = (tab, focus = false) => {
    if (scroller && current) scrollOf.set(current, scroller.scrollTop);
    current = tab;
    for (const t of tabs) {
      const selected = t === tab;
      t.setAttribute('aria-selected', String(selected));
      t.tabIndex = selected ? 0 : -1;
      document.getElementById(t.getAttribute('aria-controls')).hidden = !selected;
    }
    if (scroller) scroller.scrollTop = scrollOf.get(tab) ?? 0;
    if (focus) tab.focus();
    onSelect(tab.id);
  };
  for (const tab of tabs) tab.addEventListener('click', () => select(tab));
  tablist.addEventListener('keydown', (event) => {
    const i = tabs.indexOf(document.activeElement);
    if (i < 0) return;
    if (event.key === 'ArrowRight') select(tabs[(i + 1) % tabs.length], true);
    else if (event.key === 'ArrowLeft') select(tabs[(i + tabs.length - 1) % tabs.length], true);
    else if (event.key === 'Home') select(tabs[0], true);
    else if (event.key === 'End') select(tabs[tabs.length - 1], true);
    else return;
    event.preventDefault();
  });
  return {
    select: (id) => {
      const tab = tabs.find((t) => t.id === id);
      if (tab) select(tab);
    },
  };
}
