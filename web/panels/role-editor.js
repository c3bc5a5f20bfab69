// The joint-role editor: when names and topology do not find every body part, the user says
// which joint is which. Edits go to the analysis of that file.
const roleOrder = ['pelvis', 'spine', 'neck', 'head', 'clavicle_l', 'shoulder_l', 'elbow_l', 'wrist_l', 'hip_l', 'knee_l', 'ankle_l', 'toe_l',
  'clavicle_r', 'shoulder_r', 'elbow_r', 'wrist_r', 'hip_r', 'knee_r', 'ankle_r', 'toe_r'];

export class RoleEditor {
  constructor(dialog, onSave) {
    this.dialog = dialog;
    this.onSave = onSave;
    this.form = dialog.querySelector('form');
    this.fields = dialog.querySelector('.role-fields');
    this.title = dialog.querySelector('.role-title');
    this.form.addEventListener('submit', (event) => {
      if (event.submitter?.value !== 'save') return;
      const edits = {};
      for (const select of this.fields.querySelectorAll('select')) {
        if (select.value !== select.dataset.initial) edits[select.name] = select.value || null;
      }
      this.onSave(this.file.id, { ...(this.file.roleEdits ?? {}), ...edits });
    });
  }

  open(file) {
    this.file = file;
    this.title.textContent = `Joint roles of ${file.name}`;
    const current = { ...Object.fromEntries(Object.entries(file.roles.roles).map(([role, r]) => [role, r.joint])), ...(file.roleEdits ?? {}) };
    const rows = roleOrder.map((role) => {
      const row = document.createElement('div');
      row.className = 'row';
      const label = document.createElement('label');
      label.htmlFor = `role-${role}`;
      label.textContent = role.replace('_l', ' (left)').replace('_r', ' (right)');
      if (file.roles.missing.includes(role) && !file.roleEdits?.[role]) label.textContent += ' — not found';
      const select = document.createElement('select');
      select.id = `role-${role}`;
      select.name = role;
      select.append(Object.assign(document.createElement('option'), { value: '', textContent: '(none)' }));
      for (const joint of file.jointNames) select.append(Object.assign(document.createElement('option'), { value: joint, textContent: joint }));
      select.value = current[role] ?? '';
      select.dataset.initial = select.value;
      row.append(label, select);
      return row;
    });
    this.fields.replaceChildren(...rows);
    this.dialog.showModal();
  }
}

/** True when a role the gait analysis needs was not found (and not edited). */
export function needsRoles(file) {
  return !!file.roles && file.roles.missing.some((role) => !file.roleEdits?.[role] && !role.startsWith('toe'));
}
