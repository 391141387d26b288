"""Scenes: fixtures (MJCF), named locations, spawn regions and the object database (YAML)."""

from flexbt.scene.objects import ObjectDatabase, ObjectSpec
from flexbt.scene.spec import Location, SceneSpec, available_scenes, load_scene_spec

__all__ = ["Location", "ObjectDatabase", "ObjectSpec", "SceneSpec", "available_scenes",
           "load_scene_spec"]
