#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The ROS 2 package ros2/nbv_msgs describes the types of idl/nbv.idl.

Each .msg file is translated to IDL by Debian's rosidl_adapter (what `rosidl translate` and colcon
run), and both that IDL and the project's own idl/nbv.idl are read by rosidl_parser. Every struct
of nbv.idl, `nbv_msgs::msg::dds_::<Type>_` (the rmw_cyclonedds wire name), must have a .msg
`nbv_msgs/msg/<Type>` with the same members in the same order, the same types and array sizes, and
the same keys. .msg files have no key syntax, so a key field is marked by a comment starting with
"@key"; ROS 2 itself treats the topics as keyless.

Usage: ros2_msgs_test.py <source dir>
"""
import pathlib
import re
import sys
import tempfile

from rosidl_adapter.msg import convert_msg_to_idl
from rosidl_parser import definition
from rosidl_parser.parser import parse_idl_file, parse_idl_string

PACKAGE = 'nbv_msgs'


def describe_type(type_):
    """A comparable description: the DDS form (dds_ module, trailing _) is mapped to the ROS one."""
    if isinstance(type_, definition.AbstractNestedType):
        inner = describe_type(type_.value_type)
        if isinstance(type_, definition.Array):
            return f'{inner}[{type_.size}]'
        if isinstance(type_, definition.BoundedSequence):
            return f'{inner}[<={type_.maximum_size}]'
        return f'{inner}[]'
    if isinstance(type_, definition.NamespacedType):
        namespaces = [n for n in type_.namespaces if n != 'dds_']
        return '::'.join(namespaces + [type_.name.rstrip('_')])
    if isinstance(type_, definition.AbstractString):
        return type(type_).__name__
    return type_.typename


def has_annotation(member, name):
    return any(a.name == name for a in member.annotations)


def is_marked_key(member):
    for annotation in member.annotations:
        if annotation.name == 'verbatim' and annotation.value.get('language') == 'comment':
            if annotation.value.get('text', '').lstrip().startswith('@key'):
                return True
    return False


def describe(structure, key_rule):
    return [(m.name, describe_type(m.type), key_rule(m)) for m in structure.members]


def project_types(idl_path):
    """nbv.idl holds every struct in one file; rosidl_parser reads one struct per file."""
    text = idl_path.read_text()
    structs = re.findall(r'@final struct \w+ \{.*?\n\};', text, re.S)
    types = {}
    for struct in structs:
        content = parse_idl_string(
            'module nbv_msgs { module msg { module dds_ {\n' + struct + '\n}; }; };\n')
        (message,) = content.get_elements_of_type(definition.Message)
        named = message.structure.namespaced_type
        if named.namespaces != [PACKAGE, 'msg', 'dds_'] or not named.name.endswith('_'):
            raise SystemExit(f'{idl_path}: {named.name} is not named {PACKAGE}::msg::dds_::<Type>_')
        if not has_annotation(message.structure, 'final'):
            raise SystemExit(f'{idl_path}: {named.name} is not @final (XCDR1, as ROS 2)')
        types[named.name[:-1]] = describe(message.structure, lambda m: has_annotation(m, 'key'))
    return types


def ros_types(package_dir):
    types = {}
    with tempfile.TemporaryDirectory() as out:
        for msg in sorted((package_dir / 'msg').glob('*.msg')):
            idl = convert_msg_to_idl(package_dir.absolute(), PACKAGE,
                                     msg.relative_to(package_dir), pathlib.Path(out))
            content = parse_idl_file(definition.IdlLocator(pathlib.Path(out), idl.name)).content
            (message,) = content.get_elements_of_type(definition.Message)
            named = message.structure.namespaced_type
            assert named.namespaces == [PACKAGE, 'msg'], named.namespaces
            types[named.name] = describe(message.structure, is_marked_key)
    return types


def main():
    source = pathlib.Path(sys.argv[1])
    idl_types = project_types(source / 'idl' / 'nbv.idl')
    msg_types = ros_types(source / 'ros2' / PACKAGE)
    errors = []
    for name in sorted(set(idl_types) | set(msg_types)):
        if name not in msg_types:
            errors.append(f'idl/nbv.idl has {name}_ but ros2/{PACKAGE}/msg/{name}.msg is missing')
        elif name not in idl_types:
            errors.append(f'ros2/{PACKAGE}/msg/{name}.msg has no {name}_ in idl/nbv.idl')
        elif idl_types[name] != msg_types[name]:
            for index, (a, b) in enumerate(zip(idl_types[name], msg_types[name])):
                if a != b:
                    errors.append(f'{name} member {index}: idl {a} vs msg {b}')
            if len(idl_types[name]) != len(msg_types[name]):
                errors.append(f'{name}: idl has {len(idl_types[name])} members, '
                              f'msg {len(msg_types[name])}')
    for error in errors:
        print('MISMATCH', error)
    keys = sum(key for members in idl_types.values() for _, _, key in members)
    print(f'{len(idl_types)} types, {sum(map(len, idl_types.values()))} members, {keys} keys '
          f'compared: {"equal" if not errors else f"{len(errors)} differences"}')
    return 1 if errors else 0


if __name__ == '__main__':
    sys.exit(main())
