/*
 * estimate.c: the finite-memory observer from C, on a log read from stdin.
 *
 * Reads CSV rows `t,position,input` (a header line first, then one row per sample: time in
 * seconds, position in rad, input in V) and prints
 * `t,position,input,velocity,acceleration,ready,disturbance` (the columns of
 * `algobs estimate`; the estimates empty where ready is 0).
 *
 *   estimate [--a A] [--b B] [--mu MU] [--window T] [--hold] [--f32] < log.csv > estimates.csv
 *
 * Defaults: the paper's motor (A = 61.14, B = 15.14), mu = 0 (the friction is part of the
 * constant disturbance), window 0.1 s, smooth input; --hold: row k's input was output at t_k
 * and held until t_(k+1), as `algobs estimate --input-model hold`. --f32: the single-precision
 * observer (algobs_fm32_*: each row's step and position increment in float, as a controller
 * would feed it), as `algobs estimate --precision f32`.
 *
 * It does what `algobs estimate` does with a CSV log, so the two agree to rounding:
 * - times relative to the first row, its integer and fractional digits subtracted apart (a
 *   long log keeps the resolution of its stamps);
 * - the nominal step (it only sizes the observer's ring) is the first interval to 4
 *   significant digits, at most a third of the window;
 * - the state lives in one heap buffer of algobs_fm_size() bytes (on a target: a static
 *   buffer of that size, aligned to ALGOBS_FM_ALIGN).
 *
 * Build (scripts/c-example.sh does it):
 *   cargo build --release -p algobs-c
 *   gcc -O2 -Icrates/algobs-c/include examples/c/estimate.c target/release/libalgobs_c.a \
 *       -lm -lpthread -ldl -o estimate
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "algobs.h"

/* A time stamp as its integer part and the value of its fractional digits. */
typedef struct {
    long long whole;
    double frac;
} stamp;

static int parse_stamp(const char *text, stamp *s) {
    const char *p = text;
    int neg = 0;
    if (*p == '-' || *p == '+') {
        neg = (*p == '-');
        p++;
    }
    const char *q = p;
    while (*q >= '0' && *q <= '9') q++;
    int plain = (*q == '.' || *q == '\0') && (q > p || *q == '.');
    if (plain && *q == '.') {
        const char *r = q + 1;
        while (*r >= '0' && *r <= '9') r++;
        plain = (*r == '\0');
    }
    if (!plain || q - p > 18) {
        /* Exponent or other form: split the parsed value. */
        char *end;
        double v = strtod(text, &end);
        if (end == text || *end != '\0') return -1;
        double w = trunc(v);
        s->whole = (long long)w;
        s->frac = v - w;
        return 0;
    }
    s->whole = q > p ? strtoll(p, NULL, 10) : 0;
    s->frac = *q == '.' && q[1] != '\0' ? strtod(q, NULL) : 0.0;
    if (neg) {
        s->whole = -s->whole;
        s->frac = -s->frac;
    }
    return 0;
}

static double since(const stamp *s, const stamp *s0) {
    return (double)(s->whole - s0->whole) + (s->frac - s0->frac);
}

/* x to 4 significant digits (the CLI's nominal step). */
static double four_digits(double x) {
    if (!(x > 0.0) || !isfinite(x)) return x;
    int e = (int)floor(log10(x)) - 3;
    double r;
    if (e < 0) {
        double unit = pow(10.0, -e);
        r = round(x * unit) / unit;
    } else {
        double unit = pow(10.0, e);
        r = round(x / unit) * unit;
    }
    return r > 0.0 ? r : x;
}

static double number(const char *text, long line, const char *column) {
    char *end;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || !isfinite(v)) {
        fprintf(stderr, "estimate: line %ld: %s '%s' is not a finite number\n", line, column,
                text);
        exit(1);
    }
    return v;
}

/* Strip a line end and surrounding blanks in place. */
static char *trim(char *s) {
    while (*s == ' ' || *s == '\t') s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == '\n' || s[n - 1] == '\r' || s[n - 1] == ' ' || s[n - 1] == '\t'))
        s[--n] = '\0';
    return s;
}

typedef struct {
    char t[64], position[64], input[64];
    double tv, pv, uv;
} row;

static void print_row(const row *r, const algobs_estimate *e) {
    if (e->ready) {
        printf("%s,%s,%s,%.17g,%.17g,1,", r->t, r->position, r->input, e->velocity,
               e->acceleration);
        if (e->disturbance_ready) printf("%.17g", e->disturbance);
        putchar('\n');
    } else {
        printf("%s,%s,%s,,,0,\n", r->t, r->position, r->input);
    }
}

/* The single-precision estimate as the double one (every float is a double). */
static algobs_estimate widen(const algobs_estimate_f32 *e) {
    algobs_estimate w = {0};
    if (e->ready) {
        w.velocity = e->velocity;
        w.acceleration = e->acceleration;
        w.disturbance = e->disturbance;
        w.ready = 1;
        w.disturbance_ready = 1;
    }
    return w;
}

static void check(int rc, const char *what) {
    if (rc != ALGOBS_OK) {
        fprintf(stderr, "estimate: %s: %s\n", what, algobs_error_message(rc));
        exit(1);
    }
}

int main(int argc, char **argv) {
    algobs_fm_config config = {.a = 61.14, .b = 15.14, .mu = 0.0, .window = 0.1, .step = 0.0,
                               .direction_threshold = 0.0, .input_model = ALGOBS_INPUT_SMOOTH};
    int single = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--hold") == 0) {
            config.input_model = ALGOBS_INPUT_HOLD;
            continue;
        }
        if (strcmp(a, "--f32") == 0) {
            single = 1;
            continue;
        }
        if (i + 1 >= argc) {
            fprintf(stderr,
                    "usage: estimate [--a A] [--b B] [--mu MU] [--window T] [--hold] [--f32]\n");
            return 2;
        }
        double v = number(argv[++i], 0, a);
        if (strcmp(a, "--a") == 0) config.a = v;
        else if (strcmp(a, "--b") == 0) config.b = v;
        else if (strcmp(a, "--mu") == 0) config.mu = v;
        else if (strcmp(a, "--window") == 0) config.window = v;
        else {
            fprintf(stderr, "estimate: unknown option %s\n", a);
            return 2;
        }
    }

    char buf[512];
    long line = 1;
    if (!fgets(buf, sizeof buf, stdin)) {
        fprintf(stderr, "estimate: empty input (a header line t,position,input first)\n");
        return 1;
    }
    printf("t,position,input,velocity,acceleration,ready,disturbance\n");

    void *state = NULL;
    stamp s0 = {0, 0.0};
    row first = {0}, prev = {0};
    int rows = 0;
    double prev_input = 0.0, last_t = 0.0;
    while (fgets(buf, sizeof buf, stdin)) {
        line++;
        char *s = trim(buf);
        if (*s == '\0' || *s == '#') continue;
        row r;
        char *f[3];
        f[0] = s;
        f[1] = strchr(f[0], ',');
        f[2] = f[1] ? strchr(f[1] + 1, ',') : NULL;
        if (!f[1] || !f[2] || strchr(f[2] + 1, ',')) {
            fprintf(stderr, "estimate: line %ld: expected 3 fields t,position,input\n", line);
            return 1;
        }
        *f[1]++ = '\0';
        *f[2]++ = '\0';
        for (int j = 0; j < 3; j++) f[j] = trim(f[j]);
        snprintf(r.t, sizeof r.t, "%s", f[0]);
        snprintf(r.position, sizeof r.position, "%s", f[1]);
        snprintf(r.input, sizeof r.input, "%s", f[2]);
        stamp st;
        if (parse_stamp(f[0], &st) != 0) {
            fprintf(stderr, "estimate: line %ld: t '%s' is not a number\n", line, f[0]);
            return 1;
        }
        if (rows == 0) s0 = st;
        r.tv = since(&st, &s0);
        r.pv = number(f[1], line, "position");
        r.uv = number(f[2], line, "input");
        /* A held input: the value over the interval ending at this row is the previous row's. */
        double u = config.input_model == ALGOBS_INPUT_HOLD && rows > 0 ? prev_input : r.uv;
        prev_input = r.uv;
        if (rows > 0 && !(r.tv > last_t)) {
            fprintf(stderr, "estimate: line %ld: the time does not increase\n", line);
            return 1;
        }
        last_t = r.tv;
        rows++;
        algobs_estimate e = {0};
        if (rows == 1) {
            first = r;
            first.uv = u;
            continue; /* the nominal step needs the first interval */
        }
        if (rows == 2) {
            config.step = four_digits(r.tv - first.tv);
            if (config.step > config.window / 3.0) config.step = config.window / 3.0;
            char why[256];
            /* Each precision's own check: f32 also needs B times the window at most 3. */
            int ok = single ? algobs_fm32_check(&config, why, sizeof why)
                            : algobs_fm_check(&config, why, sizeof why);
            if (ok != ALGOBS_OK) {
                fprintf(stderr, "estimate: %s\n", why);
                return 1;
            }
            size_t size = single ? algobs_fm32_size(config.window, config.step)
                                 : algobs_fm_size(config.window, config.step);
            /* aligned_alloc wants a multiple of the alignment. */
            size = (size + ALGOBS_FM_ALIGN - 1) / ALGOBS_FM_ALIGN * ALGOBS_FM_ALIGN;
            state = aligned_alloc(ALGOBS_FM_ALIGN, size);
            if (!state) {
                fprintf(stderr, "estimate: out of memory (%zu bytes)\n", size);
                return 1;
            }
            if (single) {
                algobs_estimate_f32 e32;
                check(algobs_fm32_init(state, size, &config), "init");
                check(algobs_fm32_update(state, 0.0f, 0.0f, (float)first.uv, &e32), "update");
                e = widen(&e32);
            } else {
                check(algobs_fm_init(state, size, &config), "init");
                check(algobs_fm_update(state, first.tv, first.pv, first.uv, &e), "update");
            }
            print_row(&first, &e);
            prev = first;
        }
        if (single) {
            /* Step and increment computed in double from the row's values, then rounded once. */
            algobs_estimate_f32 e32;
            check(algobs_fm32_update(state, (float)(r.tv - prev.tv), (float)(r.pv - prev.pv),
                                     (float)u, &e32),
                  "update");
            e = widen(&e32);
        } else {
            check(algobs_fm_update(state, r.tv, r.pv, u, &e), "update");
        }
        prev = r;
        print_row(&r, &e);
    }
    if (rows == 1) {
        algobs_estimate none = {0};
        print_row(&first, &none);
    }
    free(state);
    return 0;
}
