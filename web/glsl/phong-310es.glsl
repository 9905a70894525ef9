// Generated from wgsl/phong.wgsl by `phongkit export --target glsl-310es` (naga 30.0.2). Do not edit.
// Refresh every include with `phongkit export --all --out-dir glsl`.
// Host shader: start with `#version 310 es` and `precision highp float;`, then include this file.
#ifndef PHONGKIT_PHONG_GLSL
#define PHONGKIT_PHONG_GLSL

struct PhongMaterial {
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
    float shininess;
};
struct PhongDirectionalLight {
    vec3 direction;
    vec3 color;
    vec3 specular;
};
struct PhongPointLight {
    vec3 position;
    vec3 color;
    vec3 specular;
    vec3 attenuation;
};
struct PhongSpotLight {
    vec3 position;
    vec3 direction;
    vec3 color;
    vec3 specular;
    vec3 attenuation;
    float cos_inner;
    float cos_outer;
};

vec3 phong_safe_normalize(vec3 v) {
    float len = length(v);
    return ((len >= 1.0842022e-19) ? (v / vec3(len)) : vec3(0.0));
}

float phong_length(vec3 v_1) {
    return length(v_1);
}

float phong_pow(float x, float e) {
    return pow(x, e);
}

vec3 phong_ambient(vec3 ambient_light, PhongMaterial m) {
    return (ambient_light * m.ambient);
}

vec3 phong_diffuse(vec3 n, vec3 l, vec3 kd, vec3 light_color) {
    float n_dot_l = max(dot(n, l), 0.0);
    return ((kd * light_color) * n_dot_l);
}

vec3 phong_specular(vec3 n_1, vec3 l_1, vec3 v_2, vec3 ks, float shininess, vec3 light_specular) {
    float n_dot_l_1 = dot(n_1, l_1);
    if ((n_dot_l_1 <= 0.0)) {
        return vec3(0.0);
    }
    vec3 r = (((2.0 * n_dot_l_1) * n_1) - l_1);
    float r_dot_v = dot(r, v_2);
    if ((r_dot_v <= 0.0)) {
        return vec3(0.0);
    }
    float _e21 = phong_pow(r_dot_v, shininess);
    return ((ks * light_specular) * _e21);
}

float phong_attenuation(float distance_, vec3 coefficients) {
    float denominator = ((coefficients.x + (coefficients.y * distance_)) + ((coefficients.z * distance_) * distance_));
    return (1.0 / max(denominator, 1.1754944e-38));
}

float phong_spot_theta(PhongSpotLight light, vec3 l_2) {
    vec3 _e4 = phong_safe_normalize(light.direction);
    return dot(-(l_2), _e4);
}

float phong_spot_cone_hard(float theta, float cos_outer) {
    return ((theta >= cos_outer) ? 1.0 : 0.0);
}

float phong_spot_cone_smooth(float theta_1, float cos_inner, float cos_outer_1) {
    return clamp(((theta_1 - cos_outer_1) / (cos_inner - cos_outer_1)), 0.0, 1.0);
}

float phong_spot_factor(PhongSpotLight light_1, vec3 l_3) {
    float _e2 = phong_spot_theta(light_1, l_3);
    float _e4 = phong_spot_cone_hard(_e2, light_1.cos_outer);
    float _e7 = phong_spot_cone_smooth(_e2, light_1.cos_inner, light_1.cos_outer);
    return ((light_1.cos_inner <= light_1.cos_outer) ? _e4 : _e7);
}

vec3 phong_directional(PhongDirectionalLight light_2, PhongMaterial m_1, vec3 normal, vec3 view_dir) {
    vec3 _e4 = phong_safe_normalize(normal);
    vec3 _e5 = phong_safe_normalize(view_dir);
    vec3 _e8 = phong_safe_normalize(-(light_2.direction));
    vec3 _e11 = phong_diffuse(_e4, _e8, m_1.diffuse, light_2.color);
    vec3 _e15 = phong_specular(_e4, _e8, _e5, m_1.specular, m_1.shininess, light_2.specular);
    return (_e11 + _e15);
}

vec3 phong_point(PhongPointLight light_3, PhongMaterial m_2, vec3 position, vec3 normal_1, vec3 view_dir_1) {
    vec3 _e5 = phong_safe_normalize(normal_1);
    vec3 _e6 = phong_safe_normalize(view_dir_1);
    vec3 to_light = (light_3.position - position);
    vec3 _e9 = phong_safe_normalize(to_light);
    float _e10 = phong_length(to_light);
    float _e12 = phong_attenuation(_e10, light_3.attenuation);
    vec3 _e15 = phong_diffuse(_e5, _e9, m_2.diffuse, light_3.color);
    vec3 _e19 = phong_specular(_e5, _e9, _e6, m_2.specular, m_2.shininess, light_3.specular);
    return (_e12 * (_e15 + _e19));
}

vec3 phong_spot(PhongSpotLight light_4, PhongMaterial m_3, vec3 position_1, vec3 normal_2, vec3 view_dir_2) {
    vec3 _e5 = phong_safe_normalize(normal_2);
    vec3 _e6 = phong_safe_normalize(view_dir_2);
    vec3 to_light_1 = (light_4.position - position_1);
    vec3 _e9 = phong_safe_normalize(to_light_1);
    float _e10 = phong_spot_factor(light_4, _e9);
    float _e11 = phong_length(to_light_1);
    float _e13 = phong_attenuation(_e11, light_4.attenuation);
    float factor = (_e10 * _e13);
    vec3 _e17 = phong_diffuse(_e5, _e9, m_3.diffuse, light_4.color);
    vec3 _e21 = phong_specular(_e5, _e9, _e6, m_3.specular, m_3.shininess, light_4.specular);
    return (factor * (_e17 + _e21));
}

vec3 phong_saturate(vec3 color) {
    return clamp(color, vec3(0.0), vec3(1.0));
}

#endif // PHONGKIT_PHONG_GLSL
