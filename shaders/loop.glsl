/* The GPU-resident loop's state block (layout.h, "The GPU-resident loop"): dispatch slots, counts, halt, and one
 * stats record per iteration of the batch. Included after mesh.glsl by loop_plan and the scan passes. */

uint loop_get(uint word) { return g_loop.v[word]; }
void loop_set(uint word, uint value) { g_loop.v[word] = value; }
bool loop_halted() { return g_loop.v[GDMR_LOOP_HALT] != GDMR_HALT_NONE; }

/* Slot `s` gets n items in groups of `local_size` invocations (0 items: 0 groups, the pass does nothing). */
void set_slot(uint s, uint n, uint local_size) {
  g_loop.v[4u * s] = (n + local_size - 1u) / local_size;
  g_loop.v[4u * s + 1u] = 1u;
  g_loop.v[4u * s + 2u] = 1u;
  g_loop.v[4u * s + 3u] = n;
}
void clear_slots() {
  for (uint s = 0u; s < GDMR_NUM_SLOTS; ++s) set_slot(s, 0u, 1u);
}
/* Stops the batch: every later pass finds an empty slot. */
void halt(uint why) {
  g_loop.v[GDMR_LOOP_HALT] = why;
  clear_slots();
}

/* The stats record of the iteration in progress. */
uint stat_word(uint field) { return GDMR_LOOP_STATS + GDMR_STAT_WORDS * g_loop.v[GDMR_LOOP_DONE] + field; }
void stat_set(uint field, uint value) { g_loop.v[stat_word(field)] = value; }
uint stat_get(uint field) { return g_loop.v[stat_word(field)]; }
