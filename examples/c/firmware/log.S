/* The recorded log (f32 triples dt, dy, input), embedded in flash: LOG_FILE is its path. */
    .section .rodata.log, "a"
    .balign 4
    .global algobs_log, algobs_log_end
algobs_log:
    .incbin LOG_FILE
algobs_log_end:
