/* A saved state linked into a board image's flash, 4-byte aligned (what
 * IDRA_IM_STORAGE_IN_PLACE needs): the file REPLAY_STATE_FILE, a quoted
 * path the build sets, between replay_state and replay_state_end. */
  .section .rodata.replay_state, "a"
  .balign 4
  .global replay_state
replay_state:
  .incbin REPLAY_STATE_FILE
  .global replay_state_end
replay_state_end:
