// The surviving fragment of a cell carries its slot into the integer target.
flat in uint v_slot;
layout(location = 0) out uint o_slot;

void main() { o_slot = v_slot; }
