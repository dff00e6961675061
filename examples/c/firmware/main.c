/*
 * The C API on the target: a bare-metal C program for the STM32F405 (Cortex-M4F) that runs
 * the single-precision observer through libalgobs_c.a (built for thumbv7em-none-eabihf,
 * no_std) on a recorded log in flash, in a static state buffer, and prints every estimate
 * over semihosting in the Rust firmware's format (embedded/stm32f405: `E k velocity
 * acceleration disturbance` as f32 bits in hex, then the SysTick line `T ...`), so that
 * scripts/firmware.sh checks it against the host the same way. No C library: its own start-up
 * code and semihosting calls.
 */
#include <stdint.h>

#include "algobs.h"

extern const unsigned char algobs_log[], algobs_log_end[];

/* The observer's state: the header and 411 slots (a 0.05 s window at 8 kHz, steps >= 0.98 h). */
static _Alignas(ALGOBS_FM_ALIGN) unsigned char state[ALGOBS_FM32_HEADER_BYTES +
                                                      ALGOBS_FM32_SLOT_BYTES * 411];

/* ARM semihosting: operation `op` with its argument block. */
static int semihost(int op, const void *arg) {
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

static void semihost_exit(int ok) {
    /* SYS_EXIT with ADP_Stopped_ApplicationExit, or ADP_Stopped_RunTimeErrorUnknown. */
    semihost(0x18, (const void *)(uintptr_t)(ok ? 0x20026 : 0x20023));
    for (;;) {
    }
}

static char out[2048];
static unsigned used;
static int host_stdout = -1;

static void flush(void) {
    if (host_stdout < 0) {
        /* SYS_OPEN ":tt" in mode "w" (4): the host's stdout. */
        const void *open_args[3] = {":tt", (const void *)4, (const void *)3};
        host_stdout = semihost(0x01, open_args);
    }
    const void *write_args[3] = {(const void *)(intptr_t)host_stdout, out,
                                 (const void *)(uintptr_t)used};
    semihost(0x05, write_args); /* SYS_WRITE */
    used = 0;
}

static void put(const char *s) {
    while (*s) {
        if (used == sizeof out) flush();
        out[used++] = *s++;
    }
}

static void put_hex(uint32_t x) {
    char s[10];
    s[0] = ' ';
    for (int i = 0; i < 8; i++) s[1 + i] = "0123456789abcdef"[(x >> (28 - 4 * i)) & 0xf];
    s[9] = '\0';
    put(s);
}

static void put_dec(uint64_t x) {
    char s[22];
    int i = 21;
    s[i] = '\0';
    do {
        s[--i] = (char)('0' + x % 10);
        x /= 10;
    } while (x);
    s[--i] = ' ';
    put(s + i);
}

static uint32_t bits(float f) {
    union {
        float f;
        uint32_t u;
    } v = {.f = f};
    return v.u;
}

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

static uint32_t elapsed(uint32_t start, uint32_t end) { return (start - end) & 0x00FFFFFFu; }

/* n turns of a two-instruction loop. */
static void __attribute__((noinline)) spin(uint32_t n) {
    __asm__ volatile("1: subs %0, %0, #1\n bne 1b" : "+r"(n));
}

static uint32_t spin_ticks(uint32_t n) {
    uint32_t t0 = SYST_CVR;
    spin(n);
    return elapsed(t0, SYST_CVR);
}

int main(void) {
    SYST_RVR = 0x00FFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 0x5; /* ENABLE | CLKSOURCE = processor clock */

    algobs_fm_config config = {.a = 61.14, .b = 15.14, .mu = 0.0, .window = 0.05,
                               .step = 1.25e-4, .direction_threshold = 0.0,
                               .input_model = ALGOBS_INPUT_SMOOTH};
    int rc = algobs_fm32_init(state, sizeof state, &config);
    if (rc != ALGOBS_OK) {
        put("error: ");
        put(algobs_error_message(rc));
        put("\n");
        flush();
        return 1;
    }
    uint32_t calib = spin_ticks(1001000) - spin_ticks(1000);
    uint32_t overhead = 0xFFFFFFFFu;
    for (int i = 0; i < 16; i++) {
        uint32_t t0 = SYST_CVR;
        uint32_t d = elapsed(t0, SYST_CVR);
        if (d < overhead) overhead = d;
    }
    const float *log = (const float *)algobs_log;
    uint32_t rows = (uint32_t)(algobs_log_end - algobs_log) / 12;
    uint64_t total = 0;
    uint32_t worst = 0;
    for (uint32_t k = 0; k < rows; k++) {
        algobs_estimate_f32 e;
        uint32_t t0 = SYST_CVR;
        rc = algobs_fm32_update(state, log[3 * k], log[3 * k + 1], log[3 * k + 2], &e);
        uint32_t d = elapsed(t0, SYST_CVR);
        total += d;
        if (d > worst) worst = d;
        if (rc != ALGOBS_OK) {
            put("error: ");
            put(algobs_error_message(rc));
            put("\n");
            flush();
            return 1;
        }
        if (e.ready) {
            put("E");
            put_dec(k);
            put_hex(bits(e.velocity));
            put_hex(bits(e.acceleration));
            put_hex(bits(e.disturbance));
            put("\n");
        }
    }
    put("T");
    put_dec(rows);
    put_dec(total);
    put_dec(worst);
    put_dec(overhead);
    put_dec(calib);
    put_dec(2000000);
    put("\n");
    flush();
    return 0;
}

/* Start-up: .data from flash, .bss zeroed, the FPU on, main, exit through semihosting. */
extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;

void reset_handler(void) {
    const uint32_t *src = &_sidata;
    for (uint32_t *p = &_sdata; p < &_edata;) *p++ = *src++;
    for (uint32_t *p = &_sbss; p < &_ebss;) *p++ = 0;
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20; /* CPACR: CP10 and CP11 full access */
    __asm__ volatile("dsb\n isb");
    semihost_exit(main() == 0);
}

static void fault_handler(void) { semihost_exit(0); }

__attribute__((section(".isr_vector"), used)) static const void *const vectors[16] = {
    &_estack,      reset_handler, fault_handler, fault_handler,
    fault_handler, fault_handler, fault_handler, 0,
    0,             0,             0,             fault_handler,
    fault_handler, 0,             fault_handler, fault_handler,
};
