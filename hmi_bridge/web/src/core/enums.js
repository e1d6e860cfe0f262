// The IDL enums as the omgidl decoder delivers them (numbers), with the names a
// person reads. Values are the enumerators' positions in idl/usar_msgs/*.idl.

export const Mode = Object.freeze({
  AUTONOMOUS: 0,
  TELEOPERATED: 1,
  WEIGHTED: 2,
  BEHAVIOUR_SWITCHING: 3,
  BEHAVIOUR_WEIGHTING: 4,
});
/** IDL enumerator names of Mode_, by value (what JSON commands carry). */
export const MODE_IDL = ["MODE_AUTONOMOUS", "MODE_TELEOPERATED", "MODE_WEIGHTED", "MODE_BEHAVIOUR_SWITCHING",
  "MODE_BEHAVIOUR_WEIGHTING"];
export const MODE_LABEL = ["autonomous", "teleoperated", "weighted", "behaviour switching", "behaviour weighting"];

export const Attention = Object.freeze({ OK: 0, NEEDS_ATTENTION: 1, OPERATOR_IN_CONTROL: 2, OFFLINE: 3 });
export const ATTENTION_LABEL = ["ok", "needs attention", "operator in control", "offline"];

export const Severity = Object.freeze({ INFO: 0, WARNING: 1, CRITICAL: 2 });
export const SEVERITY_LABEL = ["info", "warning", "critical"];

export const AlertState = Object.freeze({ RAISED: 0, ACKNOWLEDGED: 1, RESOLVED: 2 });
export const ALERT_STATE_LABEL = ["raised", "acknowledged", "resolved"];

export const VictimLabel = Object.freeze({ UNKNOWN: 0, REAL: 1, NEGATIVE: 2 });
export const VICTIM_LABEL_IDL = ["LABEL_UNKNOWN", "LABEL_REAL", "LABEL_NEGATIVE"];
export const VICTIM_LABEL_TEXT = ["unidentified", "real victim", "negative"];

export const BlobColour = Object.freeze({ RED: 0, GREEN: 1, BLUE: 2, AMBIGUOUS: 3 });

export const ReplyStatus = Object.freeze({ ACCEPTED: 0, REJECTED: 1 });

/** Returns label[v], or a visible placeholder for a value this console does not know. */
export function enumLabel(labels, v) {
  return labels[v] ?? `unknown (${v})`;
}
