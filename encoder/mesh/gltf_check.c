/*
 * gltf_check.c - what a glTF asset's JSON must hold before Draco reads it
 * (material.h: gltf_check). Draco's reader (tinygltf) reports a missing
 * image as "Error loading image." and ignores extensionsRequired; these
 * checks give the message that names the file, the buffer or image, and
 * the material that uses it.
 */
#define _POSIX_C_SOURCE 200809L
#include "material.h"
#include "diag.h"
#include "file_name.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "image_io.h"

static const char *const supported[] = {"KHR_draco_mesh_compression",
                                        "KHR_texture_transform",
                                        "KHR_mesh_quantization"};

static uint8_t *read_all_file(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    uint8_t *b = NULL;
    long len;
    if (!f)
        return NULL;
    if (fseek(f, 0, SEEK_END) == 0 && (len = ftell(f)) >= 0 && len < (1L << 30) &&
        fseek(f, 0, SEEK_SET) == 0 && (b = malloc((size_t)len + 1)) &&
        fread(b, 1, (size_t)len, f) == (size_t)len) {
        b[len] = 0;
        *n = (size_t)len;
    } else {
        free(b);
        b = NULL;
    }
    fclose(f);
    return b;
}

/* The name of the first material whose textures use image i. */
static const char *material_of_image(const cJSON *root, int img)
{
    const cJSON *mats = cJSON_GetObjectItemCaseSensitive(root, "materials");
    const cJSON *tex = cJSON_GetObjectItemCaseSensitive(root, "textures");
    const cJSON *m;
    cJSON_ArrayForEach(m, mats) {
        const cJSON *pbr = cJSON_GetObjectItemCaseSensitive(m, "pbrMetallicRoughness");
        const cJSON *refs[4] = {
            cJSON_GetObjectItemCaseSensitive(pbr, "baseColorTexture"),
            cJSON_GetObjectItemCaseSensitive(pbr, "metallicRoughnessTexture"),
            cJSON_GetObjectItemCaseSensitive(m, "normalTexture"),
            cJSON_GetObjectItemCaseSensitive(m, "occlusionTexture")};
        int k;
        for (k = 0; k < 4; k++) {
            const cJSON *ix = cJSON_GetObjectItemCaseSensitive(refs[k], "index");
            const cJSON *t, *src;
            if (!cJSON_IsNumber(ix))
                continue;
            t = cJSON_GetArrayItem(tex, ix->valueint);
            src = cJSON_GetObjectItemCaseSensitive(t, "source");
            if (cJSON_IsNumber(src) && src->valueint == img) {
                const cJSON *nm = cJSON_GetObjectItemCaseSensitive(m, "name");
                return cJSON_IsString(nm) ? nm->valuestring : "(unnamed)";
            }
        }
    }
    return NULL;
}

int gltf_check(const char *path, char *err, size_t cap)
{
    size_t n = 0, jlen;
    uint8_t *file = read_all_file(path, &n);
    const char *json;
    const char *slash = strrchr(path, '/');
    char dir[1024], sub[768];
    cJSON *root, *it;
    int rc = -1, i;
    if (!file) {
        msg(err, cap, "%s: cannot read: %s", path, strerror(errno));
        return -1;
    }
    snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - path + 1) : 0, path);
    json = (const char *)file;
    jlen = n;
    if (n >= 4 && !memcmp(file, "glTF", 4)) {
        uint32_t clen;
        if (n < 20 || memcmp(file + 16, "JSON", 4) != 0) {
            msg(err, cap, "%s: a .glb without its JSON chunk", path);
            goto out;
        }
        clen = (uint32_t)file[12] | (uint32_t)file[13] << 8 |
               (uint32_t)file[14] << 16 | (uint32_t)file[15] << 24;
        if (clen > n - 20) {
            msg(err, cap, "%s: the .glb's JSON chunk (%u bytes) runs past the "
                          "end of the file", path, clen);
            goto out;
        }
        json = (const char *)file + 20;
        jlen = clen;
    }
    root = cJSON_ParseWithLength(json, jlen);
    if (!root) {
        msg(err, cap, "%s: not valid glTF JSON", path);
        goto out;
    }
    cJSON_ArrayForEach(it, cJSON_GetObjectItemCaseSensitive(root, "extensionsRequired")) {
        size_t k, ok = 0;
        if (!cJSON_IsString(it))
            continue;
        for (k = 0; k < sizeof supported / sizeof supported[0]; k++)
            ok |= !strcmp(it->valuestring, supported[k]);
        if (!ok) {
            msg(err, cap, "%s: requires the glTF extension %s, which ptlf "
                          "does not support", path, it->valuestring);
            goto done;
        }
    }
    i = 0;
    cJSON_ArrayForEach(it, cJSON_GetObjectItemCaseSensitive(root, "buffers")) {
        const cJSON *uri = cJSON_GetObjectItemCaseSensitive(it, "uri");
        const cJSON *bl = cJSON_GetObjectItemCaseSensitive(it, "byteLength");
        char p[1400];
        struct stat st;
        if (cJSON_IsString(uri) && strncmp(uri->valuestring, "data:", 5)) {
            snprintf(p, sizeof p, "%s%s", dir, uri->valuestring);
            if (stat(p, &st) != 0) {
                msg(err, cap, "%s: buffer %d (%s): cannot open: %s", path, i,
                    file_name_of(uri->valuestring), strerror(errno));
                goto done;
            }
            if (cJSON_IsNumber(bl) && (double)st.st_size < bl->valuedouble) {
                msg(err, cap, "%s: buffer %d (%s) holds %lld bytes, its "
                              "byteLength says %.0f", path, i,
                    file_name_of(uri->valuestring), (long long)st.st_size,
                    bl->valuedouble);
                goto done;
            }
        }
        i++;
    }
    i = 0;
    cJSON_ArrayForEach(it, cJSON_GetObjectItemCaseSensitive(root, "images")) {
        const cJSON *uri = cJSON_GetObjectItemCaseSensitive(it, "uri");
        const char *mat = material_of_image(root, i);
        if (cJSON_IsString(uri) && strncmp(uri->valuestring, "data:", 5)) {
            char p[1400];
            size_t in = 0;
            uint8_t *b;
            rgb_image im;
            snprintf(p, sizeof p, "%s%s", dir, uri->valuestring);
            b = read_all_file(p, &in);
            if (!b) {
                msg(err, cap, "%s: material '%s': image %d (%s): cannot open: "
                              "%s", path, mat ? mat : "(none)", i,
                    file_name_of(uri->valuestring), strerror(errno));
                goto done;
            }
            if (image_decode(file_name_of(uri->valuestring), b, in,
                             (uint64_t)1 << 26, &im, sub, sizeof sub) != 0) {
                free(b);
                msg(err, cap, "%s: material '%s': image %d: %s", path,
                    mat ? mat : "(none)", i, sub);
                goto done;
            }
            image_free(&im);
            free(b);
        }
        i++;
    }
    rc = 0;
done:
    cJSON_Delete(root);
out:
    free(file);
    return rc;
}
