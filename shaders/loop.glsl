/* The GPU-resident loop's state block (layout.h, "The GPU-resident loop"): dispatch slots, counts, halt, and one
 * stats record per iteration of the batch. Included after mesh.glsl by loop_plan and the scan passes. */

uint loop_get(uint word) { return at_u(g_loop, word).v[0]; }
void loop_set(uint word, uint value) { at_u(g_loop, word).v[0] = value; }
bool loop_halted() { return at_u(g_loop, GDMR_LOOP_HALT).v[0] != GDMR_HALT_NONE; }

/* Slot `s` gets n items in groups of `local_size` invocations (0 items: 0 groups, the pass does nothing). */
void set_slot(uint s, uint n, uint local_size) {
  at_u(g_loop, 4u * s).v[0] = (n + local_size - 1u) / local_size;
  at_u(g_loop, 4u * s + 1u).v[0] = 1u;
  at_u(g_loop, 4u * s + 2u).v[0] = 1u;
  at_u(g_loop, 4u * s + 3u).v[0] = n;
}
void clear_slots() {
  for (uint s = 0u; s < GDMR_NUM_SLOTS; ++s) set_slot(s, 0u, 1u);
}
/* Stops the batch: every later pass finds an empty slot. */
void halt(uint why) {
  at_u(g_loop, GDMR_LOOP_HALT).v[0] = why;
  clear_slots();
}

/* The stats record of the iteration in progress. */
uint stat_word(uint field) { return GDMR_LOOP_STATS + GDMR_STAT_WORDS * at_u(g_loop, GDMR_LOOP_DONE).v[0] + field; }
void stat_set(uint field, uint value) { at_u(g_loop, stat_word(field)).v[0] = value; }
uint stat_get(uint field) { return at_u(g_loop, stat_word(field)).v[0]; }
