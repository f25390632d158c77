/* System files: INI read with libinih (ini_parse_stream), SI units.
 *
 * libinih does the key = value splitting; this file feeds it one line at a
 * time through its own reader so that it knows the line number of every key
 * (the Debian build has no INI_HANDLER_LINENO), strips '#' comments (inih
 * only knows ';' inline), drops indentation (so that inih never joins an
 * indented line onto the previous value), and checks section headers. What
 * inih accepts silently (unknown keys and sections, duplicates) is an error
 * here: a typo in a system file must not fall back to a default. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <ini.h>

#include "slew_io.h"

enum {
    SEC_BEAM, SEC_MOTOR, SEC_GEAR, SEC_HUB, SEC_SERVO,
    SEC_PAYLOAD, SEC_SHAFT, SEC_SENSOR, SEC_FRICTION, SEC_AMPLIFIER,
    SEC_CONTROLLER, SEC_COUNT
};
static const char *const section_names[SEC_COUNT] = {
    "beam", "motor", "gear", "hub", "servo", "payload", "shaft", "sensor",
    "friction", "amplifier", "controller"};

enum {
    K_LENGTH, K_EI, K_E, K_I, K_RHO, K_DENSITY, K_AREA,
    K_KT, K_KB, K_RA, K_IM, K_CV,
    K_RATIO,
    K_INERTIA,
    K_KP, K_KV,
    K_KELVIN_VOIGT, K_MODAL_DAMPING, K_LA,
    K_PAYLOAD_MASS, K_PAYLOAD_INERTIA, K_PAYLOAD_OFFSET,
    K_SHAFT_STIFFNESS, K_GAUGE_AT, K_THICKNESS,
    K_FRICTION_STATIC, K_FRICTION_COULOMB, K_VMAX, K_IMAX, K_BACKLASH,
    K_SAMPLE_RATE, K_ENCODER_COUNTS,
    K_COUNT
};

typedef struct {
    int section;
    const char *name;
    int positive; /* 1: must be > 0; 0: must be >= 0; -1: any sign */
} key_spec;

static const key_spec keys[K_COUNT] = {
    [K_LENGTH] = {SEC_BEAM, "length", 1},
    [K_EI] = {SEC_BEAM, "EI", 1},
    [K_E] = {SEC_BEAM, "E", 1},
    [K_I] = {SEC_BEAM, "I", 1},
    [K_RHO] = {SEC_BEAM, "rho", 1},
    [K_DENSITY] = {SEC_BEAM, "density", 1},
    [K_AREA] = {SEC_BEAM, "area", 1},
    [K_KT] = {SEC_MOTOR, "Kt", 1},
    [K_KB] = {SEC_MOTOR, "Kb", 0},
    [K_RA] = {SEC_MOTOR, "Ra", 1},
    [K_IM] = {SEC_MOTOR, "Im", 0},
    [K_CV] = {SEC_MOTOR, "cv", 0},
    [K_RATIO] = {SEC_GEAR, "ratio", 1},
    [K_INERTIA] = {SEC_HUB, "inertia", 0},
    [K_KP] = {SEC_SERVO, "Kp", 0},
    [K_KV] = {SEC_SERVO, "Kv", -1},
    [K_KELVIN_VOIGT] = {SEC_BEAM, "kelvin_voigt", 0},
    [K_MODAL_DAMPING] = {SEC_BEAM, "modal_damping", 0},
    [K_LA] = {SEC_MOTOR, "La", 0},
    [K_PAYLOAD_MASS] = {SEC_PAYLOAD, "mass", 0},
    [K_PAYLOAD_INERTIA] = {SEC_PAYLOAD, "inertia", 0},
    [K_PAYLOAD_OFFSET] = {SEC_PAYLOAD, "offset", -1},
    [K_SHAFT_STIFFNESS] = {SEC_SHAFT, "stiffness", 0},
    [K_GAUGE_AT] = {SEC_SENSOR, "gauge_at", 0},
    [K_THICKNESS] = {SEC_SENSOR, "thickness", 0},
    [K_FRICTION_STATIC] = {SEC_FRICTION, "static", 0},
    [K_FRICTION_COULOMB] = {SEC_FRICTION, "coulomb", 0},
    [K_VMAX] = {SEC_AMPLIFIER, "vmax", 0},
    [K_IMAX] = {SEC_AMPLIFIER, "imax", 0},
    [K_BACKLASH] = {SEC_GEAR, "backlash", 0},
    [K_SAMPLE_RATE] = {SEC_CONTROLLER, "sample_rate", 0},
    [K_ENCODER_COUNTS] = {SEC_CONTROLLER, "encoder_counts", 0},
};

/* Longest line handed to inih: its buffer is INI_MAX_LINE (200) bytes and
 * needs 3 spare. */
#define LINE_MAX_ 190

typedef struct {
    FILE *fp;
    const char *path;
    char buf[2 * LINE_MAX_ + 2]; /* raw line: room for a long comment */
    int line;     /* number of the line inih is working on */
    int section;  /* current section, -1 before the first */
    int section_line[SEC_COUNT];
    int key_line[K_COUNT];
    double val[K_COUNT];
    int failed;
    char *msg;
    size_t msglen;
} parser;

static void fail(parser *p, int line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Records the first error only: "FILE:LINE: text" (LINE omitted if 0). */
static void fail(parser *p, int line, const char *fmt, ...)
{
    if (p->failed)
        return;
    p->failed = 1;
    if (!p->msg || p->msglen == 0)
        return;
    int n = line > 0 ? snprintf(p->msg, p->msglen, "%s:%d: ", p->path, line)
                     : snprintf(p->msg, p->msglen, "%s: ", p->path);
    if (n < 0 || (size_t)n >= p->msglen)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(p->msg + n, p->msglen - (size_t)n, fmt, ap);
    va_end(ap);
    /* The message quotes the file (and its name): a control character
     * from there (a CR, an escape) must not break the one line. */
    for (char *c = p->msg; *c; c++)
        if (iscntrl((unsigned char)*c))
            *c = '?';
}

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    size_t n = strlen(s);
    while (n > 0 && isspace((unsigned char)s[n - 1]))
        s[--n] = '\0';
    return s;
}

/* A section header: "[name]" with nothing but a ';' comment after it. */
static int section_header(parser *p, char *s)
{
    char *close = strchr(s, ']');
    if (!close) {
        fail(p, p->line, "%s: missing ']' in section header", trim(s));
        return -1;
    }
    char *rest = trim(close + 1);
    if (*rest && *rest != ';') {
        fail(p, p->line, "[%.*s]: unexpected text after the section header",
             (int)(close - s - 1), s + 1);
        return -1;
    }
    *close = '\0';
    char name[64];
    snprintf(name, sizeof name, "%s", trim(s + 1));
    *close = ']';
    for (int i = 0; i < SEC_COUNT; i++) {
        if (strcasecmp(name, section_names[i]) == 0) {
            if (p->section_line[i]) {
                fail(p, p->line, "[%s]: duplicate section (first on line %d)",
                     section_names[i], p->section_line[i]);
                return -1;
            }
            p->section_line[i] = p->line;
            p->section = i;
            return 0;
        }
    }
    fail(p, p->line,
         "[%s]: unknown section (expected beam, motor, gear, hub, servo, "
         "payload, shaft, sensor, friction, amplifier or controller)",
         name);
    return -1;
}

/* One line into p->buf, bounded: a system file has short lines, and a
 * wrong path (/dev/zero, a binary) must give an error, not eat memory.
 * Returns the length, -1 at end of file, -2 on error (recorded). */
static long read_line(parser *p)
{
    size_t n = 0;
    int c, nul = 0;
    errno = 0;
    while ((c = getc(p->fp)) != EOF) {
        if (n + 1 >= sizeof p->buf) {
            fail(p, p->line + 1, "line too long (more than %d characters)",
                 (int)sizeof p->buf - 2);
            return -2;
        }
        nul |= c == '\0';
        p->buf[n++] = (char)c;
        if (c == '\n')
            break;
    }
    if (c == EOF && ferror(p->fp)) {
        fail(p, p->line + 1, "read error: %s", strerror(errno));
        return -2;
    }
    if (n == 0)
        return -1;
    p->buf[n] = '\0';
    p->line++;
    if (nul) {
        fail(p, p->line, "NUL byte in the line (not a text file?)");
        return -2;
    }
    return (long)n;
}

static char *reader(char *str, int num, void *stream)
{
    parser *p = stream;
    if (p->failed || read_line(p) < 0)
        return NULL;
    char *s = p->buf;
    if (p->line == 1 && (unsigned char)s[0] == 0xEF &&
        (unsigned char)s[1] == 0xBB && (unsigned char)s[2] == 0xBF)
        s += 3; /* UTF-8 byte order mark */
    char *hash = strchr(s, '#');
    if (hash)
        *hash = '\0';
    s = trim(s);
    if (*s == '[') {
        if (section_header(p, s) != 0)
            return NULL;
        /* inih gets the canonical header, whatever the spacing or case */
        snprintf(str, (size_t)num, "[%s]\n", section_names[p->section]);
        return str;
    }
    if (strlen(s) >= (size_t)num - 1 || strlen(s) > LINE_MAX_) {
        fail(p, p->line, "line too long (more than %d characters)",
             LINE_MAX_);
        return NULL;
    }
    /* inih wants the newline to know the line is complete. */
    snprintf(str, (size_t)num, "%s\n", s);
    return str;
}

static void expected_keys(int section, char *buf, size_t len)
{
    buf[0] = '\0';
    size_t used = 0;
    for (int k = 0; k < K_COUNT; k++) {
        if (keys[k].section != section)
            continue;
        int n = snprintf(buf + used, len - used, "%s%s", used ? ", " : "",
                         keys[k].name);
        if (n < 0 || (size_t)n >= len - used)
            return;
        used += (size_t)n;
    }
}

static int handler(void *user, const char *section, const char *name,
                   const char *value)
{
    parser *p = user;
    (void)section; /* the reader tracks the section, validated */
    if (p->failed)
        return 0;
    if (p->section < 0) {
        fail(p, p->line, "%s: key outside a section", name);
        return 0;
    }
    const char *sec = section_names[p->section];
    int k = 0;
    while (k < K_COUNT && !(keys[k].section == p->section &&
                            strcasecmp(keys[k].name, name) == 0))
        k++;
    if (k == K_COUNT) {
        char list[128];
        expected_keys(p->section, list, sizeof list);
        fail(p, p->line, "[%s] %s: unknown key (expected %s)", sec, name,
             list);
        return 0;
    }
    const char *kn = keys[k].name;
    if (p->key_line[k]) {
        fail(p, p->line, "[%s] %s: duplicate key (first set on line %d)", sec,
             kn, p->key_line[k]);
        return 0;
    }
    if (!*value) {
        fail(p, p->line, "[%s] %s: missing value", sec, kn);
        return 0;
    }
    double v;
    slew_status rc = slew_number_parse(value, &v);
    if (rc == SLEW_ERR_PARSE) {
        fail(p, p->line, "[%s] %s: '%s' is not a number", sec, kn, value);
        return 0;
    }
    if (rc != SLEW_OK) {
        fail(p, p->line, "[%s] %s: %s is out of range", sec, kn, value);
        return 0;
    }
    if (keys[k].positive >= 0 && (keys[k].positive ? !(v > 0) : !(v >= 0))) {
        fail(p, p->line, "[%s] %s: must be %s (got %s)", sec, kn,
             keys[k].positive ? "> 0" : ">= 0", value);
        return 0;
    }
    /* Alternatives that exclude each other. */
    static const int pairs[][2] = {{K_EI, K_E},       {K_EI, K_I},
                                   {K_RHO, K_DENSITY}, {K_RHO, K_AREA}};
    for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; i++) {
        for (int side = 0; side < 2; side++) {
            int other = pairs[i][1 - side];
            if (pairs[i][side] == k && p->key_line[other]) {
                fail(p, p->line, "[%s] %s: conflicts with %s on line %d (%s)",
                     sec, kn, keys[other].name, p->key_line[other],
                     i < 2 ? "give EI, or E and I" : "give rho, or density "
                                                    "and area");
                return 0;
            }
        }
    }
    p->key_line[k] = p->line;
    p->val[k] = v;
    return 1;
}

/* A required key that is absent: named with its section's line if the
 * section is there. */
static int require(parser *p, int k, const char *hint)
{
    if (p->key_line[k])
        return 0;
    int s = keys[k].section;
    if (p->section_line[s])
        fail(p, p->section_line[s], "[%s] %s: missing required key%s",
             section_names[s], keys[k].name, hint);
    else
        fail(p, 0, "[%s] %s: missing required key (no [%s] section)%s",
             section_names[s], keys[k].name, section_names[s], hint);
    return -1;
}

static double opt(const parser *p, int k, double dflt)
{
    return p->key_line[k] ? p->val[k] : dflt;
}

/* The system in the open stream fp (closed here); name labels messages. */
static slew_status load_stream(FILE *fp, const char *name, slew_system *sys,
                               char *msg, size_t msglen)
{
    parser p;
    memset(&p, 0, sizeof p);
    p.path = name;
    p.section = -1;
    p.msg = msg;
    p.msglen = msglen;
    p.fp = fp;
    if (!p.fp) {
        fail(&p, 0, "cannot open: %s", strerror(errno));
        return SLEW_ERR_IO;
    }
    int rc = ini_parse_stream(reader, &p, handler, &p);
    int read_error = ferror(p.fp);
    fclose(p.fp);
    if (p.failed)
        return read_error ? SLEW_ERR_IO : SLEW_ERR_PARSE;
    if (rc > 0) {
        fail(&p, rc, "syntax error (expected 'key = value' or '[section]')");
        return SLEW_ERR_PARSE;
    }
    if (rc < 0) {
        fail(&p, 0, "cannot parse (out of memory)");
        return SLEW_ERR_NOMEM;
    }

    const char *ei_hint = " (give EI, or E and I)";
    const char *rho_hint = " (give rho, or density and area)";
    if (require(&p, K_LENGTH, "") ||
        (!p.key_line[K_EI] &&
         require(&p, p.key_line[K_E] || p.key_line[K_I]
                         ? (p.key_line[K_E] ? K_I : K_E)
                         : K_EI,
                 ei_hint)) ||
        (!p.key_line[K_RHO] &&
         require(&p, p.key_line[K_DENSITY] || p.key_line[K_AREA]
                         ? (p.key_line[K_DENSITY] ? K_AREA : K_DENSITY)
                         : K_RHO,
                 rho_hint)) ||
        require(&p, K_KT, "") || require(&p, K_KB, "") ||
        require(&p, K_RA, "") || require(&p, K_IM, "") ||
        require(&p, K_KP, ""))
        return SLEW_ERR_PARSE;

    slew_system s = {0};
    s.length = p.val[K_LENGTH];
    s.EI = p.key_line[K_EI] ? p.val[K_EI] : p.val[K_E] * p.val[K_I];
    s.rho = p.key_line[K_RHO] ? p.val[K_RHO]
                              : p.val[K_DENSITY] * p.val[K_AREA];
    s.Kt = p.val[K_KT];
    s.Kb = p.val[K_KB];
    s.Ra = p.val[K_RA];
    s.Im = p.val[K_IM];
    /* Optional keys default to "absent" (no friction, no gear, no added
     * inertia, no velocity feedback), not to the embedded default system. */
    s.cv = opt(&p, K_CV, 0.0);
    s.gear_ratio = opt(&p, K_RATIO, 1.0);
    s.hub_inertia = opt(&p, K_INERTIA, 0.0);
    s.Kp = p.val[K_KP];
    s.Kv = opt(&p, K_KV, 0.0);
    s.kelvin_voigt = opt(&p, K_KELVIN_VOIGT, 0.0);
    s.modal_damping = opt(&p, K_MODAL_DAMPING, 0.0);
    s.La = opt(&p, K_LA, 0.0);
    s.payload_mass = opt(&p, K_PAYLOAD_MASS, 0.0);
    s.payload_inertia = opt(&p, K_PAYLOAD_INERTIA, 0.0);
    s.payload_offset = opt(&p, K_PAYLOAD_OFFSET, 0.0);
    s.shaft_stiffness = opt(&p, K_SHAFT_STIFFNESS, 0.0);
    s.gauge_at = opt(&p, K_GAUGE_AT, 0.0);
    s.thickness = opt(&p, K_THICKNESS, 0.0);
    s.friction_static = opt(&p, K_FRICTION_STATIC, 0.0);
    s.friction_coulomb = opt(&p, K_FRICTION_COULOMB, 0.0);
    s.vmax = opt(&p, K_VMAX, 0.0);
    s.imax = opt(&p, K_IMAX, 0.0);
    s.backlash = opt(&p, K_BACKLASH, 0.0);
    s.sample_rate = opt(&p, K_SAMPLE_RATE, 0.0);
    s.encoder_counts = opt(&p, K_ENCODER_COUNTS, 0.0);

    const char *bad = NULL;
    slew_status st = slew_system_check(&s, &bad);
    /* Every single value passed its own check, so what fails is a product
     * (E*I, density*area) or a derived quantity. */
    if (st != SLEW_OK && bad && strcmp(bad, "EI") == 0 && !p.key_line[K_EI]) {
        int ln = p.key_line[K_E] > p.key_line[K_I] ? p.key_line[K_E]
                                                   : p.key_line[K_I];
        fail(&p, ln, "[beam] EI: E * I overflows or vanishes; check the units");
        return SLEW_ERR_ARG;
    }
    if (st != SLEW_OK && bad && strcmp(bad, "rho") == 0 &&
        !p.key_line[K_RHO]) {
        int ln = p.key_line[K_DENSITY] > p.key_line[K_AREA]
                     ? p.key_line[K_DENSITY]
                     : p.key_line[K_AREA];
        fail(&p, ln,
             "[beam] rho: density * area overflows or vanishes; check the "
             "units");
        return SLEW_ERR_ARG;
    }
    if (st != SLEW_OK) {
        fail(&p, 0, "%s %s; check the units", bad ? bad : "system",
             st == SLEW_ERR_RANGE ? "(the system's scale is not representable)"
                                  : "is not physical");
        return SLEW_ERR_ARG;
    }
    *sys = s;
    return SLEW_OK;
}

slew_status slew_system_load(const char *path, slew_system *sys, char *msg,
                             size_t msglen)
{
    if (msg && msglen)
        msg[0] = '\0';
    if (!path || !sys) {
        if (msg && msglen)
            snprintf(msg, msglen, "no system file given");
        return SLEW_ERR_ARG;
    }
    return load_stream(fopen(path, "r"), path, sys, msg, msglen);
}

slew_status slew_system_parse(const char *text, size_t len, const char *name,
                              slew_system *sys, char *msg, size_t msglen)
{
    if (msg && msglen)
        msg[0] = '\0';
    if ((!text && len) || !name || !sys) {
        if (msg && msglen)
            snprintf(msg, msglen, "no system text given");
        return SLEW_ERR_ARG;
    }
    /* fmemopen reads the len bytes as they are (NUL bytes included, so
     * they are refused as in a file); NULL would make it allocate. */
    FILE *fp = fmemopen(len ? (void *)text : (void *)"", len, "r");
    return load_stream(fp, name, sys, msg, msglen);
}
